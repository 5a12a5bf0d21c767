#include "ehs/core/sim/uncertainty.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace ehs {

namespace {

constexpr std::uint64_t mix(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double draw(double p0, const Spread& s, RunStream& r, bool must_be_positive) noexcept {
  if (s.kind == Spread::Kind::none || s.amount == 0.0) return p0;
  const double width = s.relative ? s.amount * std::abs(p0) : s.amount;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double d = s.kind == Spread::Kind::uniform ? width * (2.0 * r.uniform01() - 1.0)
                                                     : width * r.standard_normal();
    const double p = p0 + d;
    if (!must_be_positive || p > 0.0) return p;
  }
  return p0;  // a spread so wide that 1000 draws fail: keep the nominal value
}

}  // namespace

std::string Spread::to_string() const {
  if (kind == Kind::none) return "none";
  std::string out = kind == Kind::uniform ? "uniform " : "normal ";
  char buf[32];
  const double v = relative ? amount * 100.0 : amount;
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
  if (relative) out += '%';
  return out;
}

Spread parse_spread(std::string_view text) {
  const auto bad = [&text]() {
    return std::invalid_argument("\"" + std::string(text) +
                                 "\": must be \"none\", \"uniform X%\", \"normal X%\" (X >= 0, a percent of "
                                 "the nominal value) or \"uniform X\" / \"normal X\" (absolute, SI units)");
  };
  if (text == "none") return {};
  Spread s;
  std::string_view rest;
  if (text.rfind("uniform ", 0) == 0) {
    s.kind = Spread::Kind::uniform;
    rest = text.substr(8);
  } else if (text.rfind("normal ", 0) == 0) {
    s.kind = Spread::Kind::normal;
    rest = text.substr(7);
  } else {
    throw bad();
  }
  s.relative = !rest.empty() && rest.back() == '%';
  if (s.relative) rest.remove_suffix(1);
  double v = 0.0;
  const auto res = std::from_chars(rest.data(), rest.data() + rest.size(), v);
  if (res.ec != std::errc() || res.ptr != rest.data() + rest.size() || !std::isfinite(v) || v < 0.0) throw bad();
  if (s.relative && v >= 100.0 && s.kind == Spread::Kind::uniform) {
    throw std::invalid_argument("\"" + std::string(text) + "\": a uniform spread must be below 100%");
  }
  s.amount = s.relative ? v / 100.0 : v;
  return s;
}

Spread& UncertaintySpec::at(std::string_view key) {
  return const_cast<Spread&>(std::as_const(*this).at(key));
}

const Spread& UncertaintySpec::at(std::string_view key) const {
  for (std::size_t i = 0; i < kNumUncertainParameters; ++i) {
    if (kUncertainParameters[i].key == key) return spreads[i];
  }
  throw std::out_of_range("uncertainty." + std::string(key) + ": not a parameter a study may spread");
}

void UncertaintySpec::validate(check::Problems& problems) const {
  for (std::size_t i = 0; i < kNumUncertainParameters; ++i) {
    const Spread& s = spreads[i];
    if (!(std::isfinite(s.amount) && s.amount >= 0.0)) {
      problems.add(std::string("uncertainty.").append(kUncertainParameters[i].key), s.amount, "must be finite and >= 0");
    }
  }
}

bool UncertaintySpec::any() const noexcept {
  for (const Spread& s : spreads) {
    if (s.kind != Spread::Kind::none && s.amount > 0.0) return true;
  }
  return false;
}

// The plant's stream keeps the state it had before streams had purposes, so that a Monte
// Carlo's plants are the same for the same seed; another purpose mixes its number in.
RunStream::RunStream(std::uint64_t seed, std::uint64_t run, StreamPurpose purpose) noexcept
    : state_(purpose == StreamPurpose::plant
                 ? mix(seed ^ mix(run + 0x9e3779b97f4a7c15ULL))
                 : mix(seed ^ mix(run + 0x9e3779b97f4a7c15ULL) ^
                       mix(static_cast<std::uint64_t>(purpose) * 0xd1b54a32d192ed03ULL))) {}

std::uint64_t RunStream::next() noexcept {
  state_ += 0x9e3779b97f4a7c15ULL;
  return mix(state_);
}

double RunStream::uniform01() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double RunStream::standard_normal() noexcept {
  const double u1 = 1.0 - uniform01();  // in (0, 1]
  const double u2 = uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

ActuatorParams draw_plant(const ActuatorParams& nominal, const UncertaintySpec& u, RunStream& r) {
  ActuatorParams p = nominal;
  for (std::size_t i = 0; i < kNumUncertainParameters; ++i) {  // in the draws' fixed order
    const UncertainParameter& q = kUncertainParameters[i];
    const double x = draw(nominal.*q.parameter, u.spreads[i], r, q.sign == UncertainParameter::Sign::positive);
    p.*q.parameter = q.sign == UncertainParameter::Sign::non_negative ? std::max(0.0, x) : x;
  }
  // Breakaway friction is never below sliding friction (ActuatorParams::validate).
  p.static_friction_n = std::max(p.static_friction_n, p.coulomb_friction_n);
  return p;
}

}  // namespace ehs

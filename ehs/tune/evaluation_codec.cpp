#include "ehs/tune/evaluation_codec.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "ehs/core/analysis/metric_registry.hpp"

namespace ehs::tune {

namespace {

constexpr const char* kCutShort = "a search's results arrived cut short";

class Packer {
 public:
  void u64(std::uint64_t v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void f64(double v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void str(const std::string& s) {
    u64(s.size());
    bytes.append(s);
  }
  void doubles(const std::vector<double>& v) {
    u64(v.size());
    for (const double x : v) f64(x);
  }
  void window(const WindowMetrics& w) {
    f64(w.t0_s);
    f64(w.t1_s);
    f64(w.max_abs_error_m);
    f64(w.rms_error_m);
    u64(w.samples);
  }
  void move(const MoveMetrics& v) {
    for (const double x : {v.t_start_s, v.from_m, v.to_m, v.t_end_s, v.rise_time_s, v.overshoot_percent, v.peak_m,
                           v.peak_time_s, v.settling_time_s, v.steady_state_error_m}) {
      f64(x);
    }
    u64(v.samples);
  }
  void metrics(const Metrics& m) {
    for (const RunMetric& r : kRunMetrics) {
      if (r.real != nullptr) {
        f64(m.*r.real);
      } else {
        u64(m.*r.count);
      }
    }
    window(m.final_cycle);
    u64(m.windows.size());
    for (const auto& w : m.windows) window(w);
    u64(m.moves.size());
    for (const auto& v : m.moves) move(v);
  }
  std::string bytes;
};

class Unpacker {
 public:
  explicit Unpacker(const std::string& b) : b_(b) {}
  std::uint64_t u64() {
    std::uint64_t v = 0;
    take(&v, sizeof v);
    return v;
  }
  double f64() {
    double v = 0;
    take(&v, sizeof v);
    return v;
  }
  // A count of items of at least `item_bytes` each: never more than the bytes left could hold.
  std::size_t count(std::size_t item_bytes) {
    const auto n = u64();
    if (n > (b_.size() - at_) / item_bytes) throw std::runtime_error(kCutShort);
    return static_cast<std::size_t>(n);
  }
  std::string str() {
    const auto n = count(1);
    std::string s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::vector<double> doubles() {
    std::vector<double> v(count(sizeof(double)));
    for (auto& x : v) x = f64();
    return v;
  }
  WindowMetrics window() {
    WindowMetrics w;
    w.t0_s = f64();
    w.t1_s = f64();
    w.max_abs_error_m = f64();
    w.rms_error_m = f64();
    w.samples = u64();
    return w;
  }
  MoveMetrics move() {
    MoveMetrics v;
    for (double* x : {&v.t_start_s, &v.from_m, &v.to_m, &v.t_end_s, &v.rise_time_s, &v.overshoot_percent, &v.peak_m,
                      &v.peak_time_s, &v.settling_time_s, &v.steady_state_error_m}) {
      *x = f64();
    }
    v.samples = u64();
    return v;
  }
  Metrics metrics() {
    Metrics m;
    for (const RunMetric& r : kRunMetrics) {
      if (r.real != nullptr) {
        m.*r.real = f64();
      } else {
        m.*r.count = u64();
      }
    }
    m.final_cycle = window();
    m.windows.resize(count(5 * 8));
    for (auto& w : m.windows) w = window();
    m.moves.resize(count(11 * 8));
    for (auto& v : m.moves) v = move();
    return m;
  }
  [[nodiscard]] bool done() const noexcept { return at_ == b_.size(); }

 private:
  void take(void* p, std::size_t n) {
    if (n > b_.size() - at_) throw std::runtime_error(kCutShort);
    std::memcpy(p, b_.data() + at_, n);
    at_ += n;
  }
  const std::string& b_;
  std::size_t at_ = 0;
};

}  // namespace

std::string pack_evaluations(const std::vector<Evaluation>& evaluations) {
  Packer p;
  p.u64(evaluations.size());
  for (const auto& e : evaluations) {
    p.str(e.stage);
    p.u64(e.search);
    p.doubles(e.gains);
    p.u64(e.ran ? 1 : 0);
    p.u64(e.feasible ? 1 : 0);
    p.str(e.failure);
    p.f64(e.objective);
    p.doubles(e.constraints);
    p.f64(e.merit);
    p.metrics(e.nominal);
    p.u64(e.nominal_loop ? 1 : 0);
    if (e.nominal_loop) {
      const LoopFigures& f = *e.nominal_loop;
      p.doubles({f.gain_margin_db, f.phase_margin_deg, f.disk_margin, f.peak_sensitivity, f.peak_complementary,
                 f.bandwidth_hz});
    }
  }
  return std::move(p.bytes);
}

std::vector<Evaluation> unpack_evaluations(const std::string& bytes) {
  Unpacker u(bytes);
  std::vector<Evaluation> out(u.count(8));
  for (auto& e : out) {
    e.stage = u.str();
    e.search = u.u64();
    e.gains = u.doubles();
    e.ran = u.u64() != 0;
    e.feasible = u.u64() != 0;
    e.failure = u.str();
    e.objective = u.f64();
    e.constraints = u.doubles();
    e.merit = u.f64();
    e.nominal = u.metrics();
    if (u.u64() != 0) {
      const std::vector<double> f = u.doubles();
      if (f.size() != 6) throw std::runtime_error("a candidate's loop figures arrived with the wrong count");
      e.nominal_loop = LoopFigures{f[0], f[1], f[2], f[3], f[4], f[5]};
    }
  }
  if (!u.done()) throw std::runtime_error("a search's results arrived with bytes to spare");
  return out;
}

std::string pack_strings(const std::vector<std::string>& parts) {
  Packer p;
  p.u64(parts.size());
  for (const auto& s : parts) p.str(s);
  return std::move(p.bytes);
}

std::vector<std::string> unpack_strings(const std::string& bytes) {
  Unpacker u(bytes);
  std::vector<std::string> out(u.count(8));
  for (auto& s : out) s = u.str();
  if (!u.done()) throw std::runtime_error("a search's results arrived with bytes to spare");
  return out;
}

}  // namespace ehs::tune

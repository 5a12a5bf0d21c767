#include "ehs/io/streaming_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ehs::io {

namespace {

constexpr std::size_t kBins = 4096;
constexpr double kInf = std::numeric_limits<double>::infinity();

// One wanted order statistic: it lies in [lo, hi) (or [lo, hi] when closed_hi), with `below`
// values under lo and `inside` values in the interval.
struct Target {
  std::size_t rank = 0;  // 0-based, among the finite values
  double lo = 0, hi = 0;
  bool closed_hi = true;
  std::size_t below = 0;
  std::size_t inside = 0;
  bool found = false;
  double value = 0;
  // Per pass: the histogram and its edges, or the values kept, or the count of lo itself.
  std::vector<double> edges;
  std::vector<std::size_t> hist;
  std::vector<double> kept;
  std::size_t at_lo = 0;
  enum class Mode { histogram, keep, count_lo } mode = Mode::histogram;

  [[nodiscard]] bool holds(double x) const { return x >= lo && (x < hi || (closed_hi && x == hi)); }
};

}  // namespace

StreamStats stream_stats(const SequenceReader& read, std::span<const double> qs) {
  StreamStats s;
  double sum = 0.0;
  double lo = kInf;
  double hi = -kInf;
  read([&](double x) {
    if (!std::isfinite(x)) return;
    ++s.count;
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  });
  ++s.passes;
  s.percentiles.assign(qs.size(), std::nan(""));
  if (s.count == 0) return s;
  s.mean = sum / static_cast<double>(s.count);
  s.max = hi;

  // The ranks wanted: ⌊h⌋ and ⌊h⌋ + 1 of each q, each rank once.
  std::vector<Target> targets;
  auto target_of = [&](std::size_t rank) {
    for (std::size_t k = 0; k < targets.size(); ++k) {
      if (targets[k].rank == rank) return k;
    }
    Target t;
    t.rank = rank;
    t.lo = lo;
    t.hi = hi;
    t.inside = s.count;
    targets.push_back(t);
    return targets.size() - 1;
  };
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const double q : qs) {
    const double h = q * static_cast<double>(s.count - 1);
    const auto r = static_cast<std::size_t>(std::floor(h));
    pairs.emplace_back(target_of(r), target_of(std::min(r + 1, s.count - 1)));
  }

  double sum2 = 0.0;  // in the first refining pass, in sequence order
  bool first = true;
  for (;;) {
    bool open = false;
    for (auto& t : targets) {
      if (!t.found && t.lo == t.hi) {
        t.found = true;
        t.value = t.lo;
      }
      if (t.found) continue;
      open = true;
      if (std::nextafter(t.lo, kInf) >= t.hi) {
        t.mode = Target::Mode::count_lo;  // the interval holds lo and at most hi
        t.at_lo = 0;
      } else if (t.inside <= kBins) {
        t.mode = Target::Mode::keep;
        t.kept.clear();
        t.kept.reserve(t.inside);
      } else {
        t.mode = Target::Mode::histogram;
        t.edges.resize(kBins + 1);
        for (std::size_t j = 0; j <= kBins; ++j) {
          t.edges[j] = t.lo + (t.hi - t.lo) * (static_cast<double>(j) / static_cast<double>(kBins));
        }
        t.edges[kBins] = t.hi;
        t.hist.assign(kBins, 0);
      }
    }
    if (!open && !first) break;
    read([&](double x) {
      if (!std::isfinite(x)) return;
      if (first) sum2 += (x - s.mean) * (x - s.mean);
      for (auto& t : targets) {
        if (t.found || !t.holds(x)) continue;
        switch (t.mode) {
          case Target::Mode::count_lo:
            t.at_lo += x == t.lo ? 1 : 0;
            break;
          case Target::Mode::keep:
            t.kept.push_back(x);
            break;
          case Target::Mode::histogram: {
            // The bin by division, then set right by the edges themselves, so that a value's
            // bin and the interval the bin stands for agree exactly.
            const double f = (x - t.lo) / (t.hi - t.lo) * static_cast<double>(kBins);
            auto b = std::min(kBins - 1, static_cast<std::size_t>(std::max(0.0, f)));
            while (b > 0 && x < t.edges[b]) --b;
            while (b + 1 < kBins && x >= t.edges[b + 1]) ++b;
            ++t.hist[b];
            break;
          }
        }
      }
    });
    ++s.passes;
    first = false;
    for (auto& t : targets) {
      if (t.found) continue;
      switch (t.mode) {
        case Target::Mode::count_lo:
          t.value = t.rank - t.below < t.at_lo ? t.lo : t.hi;
          t.found = true;
          break;
        case Target::Mode::keep:
          std::sort(t.kept.begin(), t.kept.end());
          t.value = t.kept[t.rank - t.below];
          t.found = true;
          break;
        case Target::Mode::histogram: {
          std::size_t cum = t.below;
          std::size_t b = 0;
          while (b + 1 < kBins && cum + t.hist[b] <= t.rank) cum += t.hist[b++];
          t.closed_hi = b + 1 == kBins && t.closed_hi;
          t.lo = t.edges[b];
          t.hi = t.edges[b + 1];
          t.below = cum;
          t.inside = t.hist[b];
          break;
        }
      }
    }
  }
  s.std = s.count > 1 ? std::sqrt(sum2 / static_cast<double>(s.count - 1)) : 0.0;
  for (std::size_t i = 0; i < qs.size(); ++i) {
    const double h = qs[i] * static_cast<double>(s.count - 1);
    const double a = targets[pairs[i].first].value;
    const double b = targets[pairs[i].second].value;
    s.percentiles[i] = a + (h - std::floor(h)) * (b - a);
  }
  return s;
}

}  // namespace ehs::io

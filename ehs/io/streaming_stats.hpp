#pragma once
/// \file Statistics of a column of numbers too long to hold (a Monte Carlo batch of 10⁶ runs
/// and more), in memory that does not grow with it: the sequence is read again as often as
/// needed, and the answers are the exact values a sort would give.
///
/// The percentiles (type 7 of Hyndman & Fan, as ehs::percentile) need the order statistics
/// at ranks ⌊h⌋ and ⌊h⌋ + 1, h = q (n − 1). The first pass counts the values and bounds them;
/// each further pass histograms, on 4096 bins, the interval still holding each wanted rank,
/// and narrows it to the bin that holds the rank; once a bin holds at most 4096 values, one
/// last pass keeps those and sorts them. Values far apart take three passes; a cluster of
/// near-equal values a few more.

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace ehs::io {

/// Reads the sequence once, calling `visit` for each value in order.
using SequenceReader = std::function<void(const std::function<void(double)>& visit)>;

struct StreamStats {
  std::size_t count = 0;
  double mean = 0, std = 0, max = 0;
  std::vector<double> percentiles;  ///< One per requested q; NaN for an empty sequence.
  std::size_t passes = 0;           ///< How many times `read` was called.
};

/// The count, mean, sample standard deviation, maximum and the q-percentiles (q in [0, 1]) of
/// the finite values of the sequence; NaN and infinities are skipped. The mean is the sum in
/// sequence order over the count, and the deviation sums (x − mean)² in order, so the results
/// do not depend on how the sequence was produced.
[[nodiscard]] StreamStats stream_stats(const SequenceReader& read, std::span<const double> qs);

}  // namespace ehs::io

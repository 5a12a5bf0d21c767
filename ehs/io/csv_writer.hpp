#pragma once
/// \file Streaming writer of timeseries.csv (docs/design.md, "Output contract"): a header row, then
/// one row per recorded sample, SI units, shortest round-trip number text. Rows are formatted
/// into a buffer flushed in blocks, so memory stays flat however long the run.

#include <filesystem>
#include <string_view>

#include <fmt/format.h>

#include "ehs/core/sim/recorder.hpp"
#include "ehs/io/atomic_file.hpp"

namespace ehs::io {

/// Column names, in order. The first eleven are the contract's; the rest are extras.
inline constexpr std::string_view kTimeseriesHeader =
    "t,y,y_d,e,u,u_sat,p_L,p_Ld,z,r,w_hat,y_dot,sigma,delta_hat,theta_z0";

class TimeseriesCsvWriter {
 public:
  /// Opens the target atomically (see AtomicFile) and writes the header.
  explicit TimeseriesCsvWriter(const std::filesystem::path& target);

  /// Appends one row. Throws std::runtime_error if a value is not finite, so that no NaN is
  /// ever written silently.
  void operator()(const Sample& s);

  /// Flushes and renames onto the target. Without it, the destructor discards the file.
  void commit();

  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }

 private:
  void flush_buffer();
  AtomicFile file_;
  fmt::memory_buffer buf_;
  std::size_t rows_ = 0;
};

}  // namespace ehs::io

#pragma once
/// \file Streaming writer of timeseries.csv (docs/design.md, "Output contract"): a header row, then
/// one row per recorded sample, SI units, shortest round-trip number text. The rows' values are
/// gathered in blocks of raw doubles, and a second thread formats and writes each full block
/// while the simulation goes on; memory stays flat however long the run.
///
/// Or, for large studies, the same samples as NumPy's .npy (`ehsctl run --format npy`): format
/// 1.0, a structured array of one record per sample with a little-endian float64 field per
/// column, named as the CSV's header, so `numpy.load` gives the columns by name and
/// `pandas.DataFrame(numpy.load(f))` the CSV's table; the values are the doubles themselves,
/// equal to the CSV's (which round-trip) bit for bit, and nothing is formatted.

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "ehs/core/sim/recorder.hpp"
#include "ehs/core/validation.hpp"
#include "ehs/core/sim/timeseries_columns.hpp"
#include "ehs/io/atomic_file.hpp"

namespace ehs::io {

/// The groups of kTimeseriesColumns (sim/timeseries_columns.hpp) a run writes: a rig plant
/// adds x_v with valve dynamics, p_A and p_B with two chambers (the paper's plant adds none, so
/// its file stays as it was); a law adds the signals it declares.
struct RigColumns : ColumnGroups {
  [[nodiscard]] static RigColumns of(const ActuatorParams& p, ControllerType law) noexcept {
    RigColumns r;
    r.spool = plant_records(p, ComponentColumns::spool);
    r.chambers = plant_records(p, ComponentColumns::chambers);
    r.law = law.index();
    return r;
  }
};

/// Every column a run writes by default, in order, as indices into kTimeseriesColumns.
[[nodiscard]] std::vector<std::size_t> timeseries_column_indices(RigColumns rig);
/// Their names.
[[nodiscard]] std::vector<std::string_view> timeseries_columns(RigColumns rig);

/// run's choice of timeseries columns, as each front-end spells it.
inline constexpr Argument kRunColumnsArgument{"columns", "--columns"};

/// The columns a comma-separated list names (`ehsctl run --columns t,y,e,u_sat`), as indices
/// into timeseries_columns(rig), in the list's order. Throws an ArgumentError
/// (kRunColumnsArgument) naming an unknown, repeated or empty column and listing the allowed
/// ones.
[[nodiscard]] std::vector<std::size_t> select_columns(std::string_view list, RigColumns rig);

/// How the samples are written.
enum class TimeseriesEncoding {
  csv,  ///< timeseries.csv, text: the output contract
  npy,  ///< timeseries.npy, binary: NumPy's format, the same columns and values
};

class TimeseriesCsvWriter {
 public:
  /// Opens the target atomically (see AtomicFile) and writes the header, with the rig's
  /// columns `rig` after the contract's and the extras. `columns` (select_columns) writes
  /// only those, in that order; empty, every column. Every value is checked for finiteness
  /// whether written or not.
  explicit TimeseriesCsvWriter(const std::filesystem::path& target, RigColumns rig = {},
                               std::vector<std::size_t> columns = {},
                               TimeseriesEncoding encoding = TimeseriesEncoding::csv);
  /// Stops the writer thread, if any, and discards the file unless commit() succeeded.
  ~TimeseriesCsvWriter();
  TimeseriesCsvWriter(const TimeseriesCsvWriter&) = delete;
  TimeseriesCsvWriter& operator=(const TimeseriesCsvWriter&) = delete;

  /// Appends one row. Throws std::runtime_error if a value is not finite, so that no NaN is
  /// ever written silently; also rethrows a failure of the writer thread (a write error).
  void operator()(const Sample& s);

  /// Writes what is left and renames onto the target. Rethrows a failure of the writer thread.
  /// Without it, the destructor discards the file.
  void commit();

  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }

  /// Blocks whose rows the calling thread formatted itself, rather than wait for the writer
  /// thread with every block queued (for the tests and benchmarks).
  [[nodiscard]] std::size_t blocks_formatted_by_caller() const;

  /// Rows per block handed to the writer thread. A run with fewer rows is formatted in the
  /// calling thread at commit(), and no thread is started.
  static constexpr std::size_t kBlockRows = 1024;

 private:
  struct Pipeline;
  struct Slot;
  void hand_off();  ///< Queues the filled block; formats queued ones while the ring is full.
  /// Formats the newest block nobody has (the lock is released meanwhile); false if none.
  bool format_newest(std::unique_lock<std::mutex>& lock);
  void write_blocks();  ///< The writer thread's loop.
  /// Writes one block, formatting it first if `format`; then the slot's text is empty.
  void write_block(const double* values, Slot& slot, bool format);
  /// n rows of columns_.size() values, appended to `out` as CSV text; `after_row(out)` is
  /// called after each row.
  template <class AfterRow>
  void format_rows(const double* values, std::size_t n, fmt::memory_buffer& out, AfterRow&& after_row) const {
    const std::size_t columns = columns_.size();
    for (std::size_t r = 0; r < n; ++r, values += columns) {
      // Each value in its shortest round-trip form, into a stack line first: the format string
      // compiled (FMT_COMPILE) and a plain char* output skip fmt's parsing and its growing
      // back-insert buffer, which were half of the CSV's cost (perf, 40 001 rows of 15 values).
      std::array<char, kNumTimeseriesColumns * kMaxValueChars + 1> line;
      char* p = line.data();
      for (std::size_t i = 0; i < columns; ++i) {
        if (i > 0) *p++ = ',';
        p = fmt::format_to(p, FMT_COMPILE("{}"), values[i]);
      }
      *p++ = '\n';
      out.append(line.data(), p);
      after_row(out);
    }
  }
  /// A double's text with its comma, at most: "-2.2250738585072014e-308,". A row has at most
  /// kNumTimeseriesColumns.
  static constexpr std::size_t kMaxValueChars = 25;
  [[nodiscard]] std::string npy_header(std::size_t rows) const;  ///< 64-byte aligned, rows padded.
  void write_bytes(std::string_view bytes);  ///< To the file, starting its writeback every MiB.

  AtomicFile file_;
  RigColumns rig_;
  std::vector<std::size_t> run_columns_;  ///< The run's columns, as indices into kTimeseriesColumns.
  std::vector<std::size_t> columns_;  ///< The file's, in its order, as indices into kTimeseriesColumns.
  std::vector<std::size_t> value_index_;  ///< Each of columns_' place in timeseries_values().
  std::size_t own_signals_ = 0;       ///< How many signals the run's law declares of its own.
  TimeseriesEncoding encoding_;
  fmt::memory_buffer chunk_;          ///< The writer thread's text of the blocks it formats.
  std::size_t unsynced_bytes_ = 0;    ///< Written since the last AtomicFile::start_writeback().
  std::unique_ptr<Pipeline> pipe_;
  double* block_ = nullptr;  ///< The block being filled: block_rows_ rows of columns_.size().
  std::size_t block_rows_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace ehs::io

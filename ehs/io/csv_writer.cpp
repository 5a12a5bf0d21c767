#include "ehs/io/csv_writer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include <fmt/compile.h>

namespace ehs::io {

namespace {
constexpr std::size_t kWritebackBytes = 1 << 20;
constexpr std::size_t kChunkBytes = 1 << 16;  ///< The writer's writes of the blocks it formats.
}

// The hand-off between the caller (the simulation) and the writer thread: a ring of kBlocks
// blocks of raw values, each with the text it formats to. The caller fills block `produced`
// (mod kBlocks) and queues it; the writer takes the blocks in order, formats each that nobody
// has formatted yet and writes its text. When every block is queued, the caller does not wait
// idle: it formats the newest queued block itself (the writer then only writes it), so the
// digits, the larger half of a run's work, are shared by both cores while the rows stay in order
// and memory bounded (kBlocks blocks of kBlockRows rows).
struct TimeseriesCsvWriter::Slot {
  enum class State { free, queued, formatting, formatted };
  std::size_t rows = 0;
  State state = State::free;
  fmt::memory_buffer text;  ///< The block's rows as text, once formatted.
};

struct TimeseriesCsvWriter::Pipeline {
  static constexpr std::size_t kBlocks = 4;

  explicit Pipeline(std::size_t values_per_block)
      : stride(values_per_block), values(new double[kBlocks * values_per_block]) {}

  [[nodiscard]] double* block(std::size_t i) const noexcept { return values.get() + (i % kBlocks) * stride; }
  [[nodiscard]] Slot& slot(std::size_t i) noexcept { return slots[i % kBlocks]; }

  std::size_t stride;                 ///< Values per block: kBlockRows rows.
  std::unique_ptr<double[]> values;   ///< kBlocks blocks, uninitialised until filled.
  std::array<Slot, kBlocks> slots;
  std::mutex m;
  std::condition_variable queued;  ///< The writer waits on it for a block (or the end).
  std::condition_variable freed;   ///< The caller waits on it for a free block.
  std::size_t produced = 0;        ///< Blocks queued.
  std::size_t consumed = 0;        ///< Blocks written.
  std::size_t by_caller = 0;       ///< Blocks the caller formatted.
  bool closing = false;            ///< No more blocks: write those queued, then stop.
  bool abandon = false;            ///< Stop now: the file is discarded.
  std::exception_ptr error;        ///< The writer's failure, rethrown to the caller.
  std::thread thread;              ///< Started at the first hand-off.
};

std::vector<std::size_t> timeseries_column_indices(RigColumns rig) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < kNumTimeseriesColumns; ++i) {
    if (rig.has(kTimeseriesColumns[i])) indices.push_back(i);
  }
  return indices;
}

std::vector<std::string_view> timeseries_columns(RigColumns rig) {
  std::vector<std::string_view> names;
  for (const std::size_t i : timeseries_column_indices(rig)) names.push_back(kTimeseriesColumns[i].name);
  return names;
}

std::vector<std::size_t> select_columns(std::string_view list, RigColumns rig) {
  const std::vector<std::string_view> names = timeseries_columns(rig);
  const auto allowed = [&] {
    std::string a;
    for (const auto n : names) a += (a.empty() ? "" : ",") + std::string(n);
    return a;
  };
  const std::string_view whole = list;
  std::vector<std::size_t> picked;
  for (;;) {
    const std::size_t comma = list.find(',');
    const std::string_view name = list.substr(0, comma);
    const auto it = std::find(names.begin(), names.end(), name);
    if (name.empty()) {
      throw ArgumentError(kRunColumnsArgument, "'" + std::string(whole) + "'",
                          "an empty column name; allowed (comma-separated): " + allowed());
    }
    if (it == names.end()) {
      throw ArgumentError(kRunColumnsArgument, "'" + std::string(whole) + "'",
                          "'" + std::string(name) + "' is not a column of this run; allowed: " + allowed());
    }
    const auto index = static_cast<std::size_t>(it - names.begin());
    if (std::find(picked.begin(), picked.end(), index) != picked.end()) {
      throw ArgumentError(kRunColumnsArgument, "'" + std::string(whole) + "'", "'" + std::string(name) + "' is named twice");
    }
    picked.push_back(index);
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return picked;
}

TimeseriesCsvWriter::TimeseriesCsvWriter(const std::filesystem::path& target, RigColumns rig,
                                         std::vector<std::size_t> columns, TimeseriesEncoding encoding)
    : file_(target), rig_(rig), run_columns_(timeseries_column_indices(rig)), encoding_(encoding) {
  chunk_.reserve(kChunkBytes + kNumTimeseriesColumns * kMaxValueChars + 1);
  // `columns` counts among the run's columns; kept as indices into kTimeseriesColumns.
  if (columns.empty()) columns_ = run_columns_;
  for (const std::size_t c : columns) {
    if (c >= run_columns_.size()) throw std::invalid_argument("timeseries.csv: no such column index");
    columns_.push_back(run_columns_[c]);
  }
  for (const std::size_t c : columns_) value_index_.push_back(row_value_index(c));
  if (rig.law < kControllerInfos.size()) own_signals_ = kControllerInfos[rig.law].signals.size();
  if (encoding_ == TimeseriesEncoding::npy) {
    write_bytes(npy_header(0));  // the row count is written over it at commit()
  } else {
    std::string header;
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      header.append(i > 0 ? "," : "").append(kTimeseriesColumns[columns_[i]].name);
    }
    write_bytes(header.append("\n"));
  }
  pipe_ = std::make_unique<Pipeline>(kBlockRows * columns_.size());
  block_ = pipe_->block(0);
}

TimeseriesCsvWriter::~TimeseriesCsvWriter() {
  if (pipe_ == nullptr || !pipe_->thread.joinable()) return;
  {
    const std::lock_guard lock(pipe_->m);
    pipe_->abandon = true;
  }
  pipe_->queued.notify_one();
  pipe_->thread.join();
}

void TimeseriesCsvWriter::operator()(const Sample& s) {
  // Every fixed column of the table, checked whether the file has it or not: those of
  // components this plant lacks are 0 (PlantExtras), and a fixed-length loop is cheaper than
  // choosing; then the law's own signals, as many as it declares.
  const std::array<double, kNumRowValues> v = timeseries_values(s);
  bool finite = true;
  for (std::size_t i = 0; i < kNumFixedColumns; ++i) finite &= std::isfinite(v[i]);
  for (std::size_t k = 0; k < own_signals_; ++k) finite &= std::isfinite(v[kNumFixedColumns + k]);
  if (!finite) {
    throw std::runtime_error(fmt::format("non-finite value in {} at t = {} s; the run is not written",
                                         file_.target().string(), s.t_s));
  }
  if (block_rows_ == kBlockRows) hand_off();
  double* row = block_ + block_rows_ * columns_.size();
  for (std::size_t i = 0; i < columns_.size(); ++i) row[i] = v[value_index_[i]];
  ++block_rows_;
  ++rows_;
}

void TimeseriesCsvWriter::hand_off() {
  Pipeline& p = *pipe_;
  if (!p.thread.joinable()) p.thread = std::thread([this] { write_blocks(); });
  std::unique_lock lock(p.m);
  if (p.error) std::rethrow_exception(p.error);
  Slot& s = p.slot(p.produced);
  s.rows = block_rows_;
  s.state = Slot::State::queued;
  ++p.produced;
  lock.unlock();
  p.queued.notify_one();
  lock.lock();
  // With every block queued, format one rather than wait for the writer.
  while (p.produced - p.consumed == Pipeline::kBlocks && !p.error) {
    if (!format_newest(lock)) p.freed.wait(lock);
  }
  if (p.error) std::rethrow_exception(p.error);
  block_ = p.block(p.produced);
  block_rows_ = 0;
}

bool TimeseriesCsvWriter::format_newest(std::unique_lock<std::mutex>& lock) {
  Pipeline& p = *pipe_;
  if (encoding_ == TimeseriesEncoding::npy) return false;  // nothing to format
  // The newest first: the writer, which takes them oldest first, is then the least likely to
  // wait for it.
  for (std::size_t i = p.produced; i > p.consumed; --i) {
    Slot& s = p.slot(i - 1);
    if (s.state != Slot::State::queued) continue;
    s.state = Slot::State::formatting;
    lock.unlock();
    // Reserved once at a block's largest text: grown step by step, it was copied and its fresh
    // pages faulted in at each growth (370 page faults of the paper run's 1 042).
    s.text.reserve(kBlockRows * (columns_.size() * kMaxValueChars + 1));
    format_rows(p.block(i - 1), s.rows, s.text, [](fmt::memory_buffer&) {});
    lock.lock();
    s.state = Slot::State::formatted;
    ++p.by_caller;
    lock.unlock();
    p.queued.notify_one();  // the writer may be waiting for this very block
    lock.lock();
    return true;
  }
  return false;
}

void TimeseriesCsvWriter::write_blocks() {
  // The writer thread: writes each queued block, in order, formatting it first unless the caller
  // has, until closing (or abandon). Its exception is kept for the caller, who rethrows it at
  // the next hand-off or at commit().
  Pipeline& p = *pipe_;
  try {
    for (;;) {
      std::size_t i = 0;
      bool format = false;
      {
        std::unique_lock lock(p.m);
        p.queued.wait(lock, [&] {
          return p.abandon || (p.closing && p.consumed == p.produced) ||
                 (p.consumed < p.produced && p.slot(p.consumed).state != Slot::State::formatting);
        });
        if (p.abandon || p.consumed == p.produced) return;
        i = p.consumed;
        format = p.slot(i).state == Slot::State::queued;
        if (format) p.slot(i).state = Slot::State::formatting;
      }
      write_block(p.block(i), p.slot(i), format);
      {
        const std::lock_guard lock(p.m);
        p.slot(i).state = Slot::State::free;
        ++p.consumed;
      }
      p.freed.notify_one();
    }
  } catch (...) {
    {
      const std::lock_guard lock(p.m);
      p.error = std::current_exception();
    }
    p.freed.notify_one();
  }
}

void TimeseriesCsvWriter::write_block(const double* values, Slot& slot, bool format) {
  if (encoding_ == TimeseriesEncoding::npy) {  // the records as they are: the doubles themselves
    write_bytes({reinterpret_cast<const char*>(values), slot.rows * columns_.size() * sizeof(double)});
    return;
  }
  if (format) {  // through one small buffer, whose pages stay warm
    format_rows(values, slot.rows, chunk_, [this](fmt::memory_buffer& b) {
      if (b.size() < kChunkBytes) return;
      write_bytes({b.data(), b.size()});
      b.clear();
    });
    write_bytes({chunk_.data(), chunk_.size()});
    chunk_.clear();
    return;
  }
  write_bytes({slot.text.data(), slot.text.size()});
  slot.text.clear();
}

std::size_t TimeseriesCsvWriter::blocks_formatted_by_caller() const {
  const std::lock_guard lock(pipe_->m);
  return pipe_->by_caller;
}

std::string TimeseriesCsvWriter::npy_header(std::size_t rows) const {
  // NumPy's format 1.0: the magic, the version, the header's length (2 bytes, little-endian),
  // then a Python dict literal padded with spaces to a newline so that the data starts at a
  // multiple of 64 bytes. The row count gets 20 characters, so the header's length is the same
  // at the start (0 rows) and at commit().
  static_assert(std::endian::native == std::endian::little, "the records are written as the CPU holds them: '<f8'");
  std::string dict("{'descr': [");
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    dict.append(i > 0 ? ", ('" : "('").append(kTimeseriesColumns[columns_[i]].name).append("', '<f8')");
  }
  dict.append("], 'fortran_order': False, 'shape': (");
  const std::string count = fmt::format("{},", rows);
  dict.append(count).append(20 - count.size(), ' ').append("), }");
  const std::size_t total = 10 + dict.size() + 1;  // with the newline
  dict.append((64 - total % 64) % 64, ' ').push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(dict.size() & 0xFF));
  out.push_back(static_cast<char>(dict.size() >> 8));
  return out.append(dict);
}

void TimeseriesCsvWriter::write_bytes(std::string_view bytes) {
  file_.write(bytes);
  unsynced_bytes_ += bytes.size();
  // The paper run's 11.6 MB took commit()'s fsync 8-10 ms when all of it was left to it; started
  // every 1 MiB, the writeback runs beside the simulation.
  if (unsynced_bytes_ >= kWritebackBytes) {
    file_.start_writeback();
    unsynced_bytes_ = 0;
  }
}

void TimeseriesCsvWriter::commit() {
  Pipeline& p = *pipe_;
  if (p.thread.joinable()) {
    std::unique_lock lock(p.m);
    // The block being filled has a free slot (hand_off waited for it).
    if (!p.error && block_rows_ > 0) {
      p.slot(p.produced).rows = block_rows_;
      p.slot(p.produced).state = Slot::State::queued;
      ++p.produced;
    }
    p.closing = true;
    lock.unlock();
    p.queued.notify_one();
    lock.lock();
    while (!p.error && format_newest(lock)) {  // the simulation is done: share what is left
    }
    lock.unlock();
    p.thread.join();
    if (p.error) std::rethrow_exception(p.error);
  } else {  // at most kBlockRows rows: no thread was needed
    p.slot(0).rows = block_rows_;
    write_block(block_, p.slot(0), true);
  }
  block_rows_ = 0;
  if (encoding_ == TimeseriesEncoding::npy) file_.overwrite_start(npy_header(rows_));
  file_.commit();
}

}  // namespace ehs::io

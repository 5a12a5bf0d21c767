#pragma once
/// \file The progress of a batch whose rows are written in index order (montecarlo's
/// runs.csv), kept in its output directory so that a batch killed part-way can be continued:
///
///   DIR/.ehsctl-partial/ROWS          the header and every row finished so far
///   DIR/.ehsctl-partial/checkpoint.json  the batch's identity, and how many rows (and bytes)
///                                        of ROWS are complete
///
/// checkpoint.json is replaced atomically, and only after the rows it counts are flushed to
/// the file, so whatever kills the process (SIGKILL, a node failure, a full disk) leaves a
/// checkpoint that the rows file holds at least. It also holds a running 64-bit FNV-1a hash
/// of those bytes (header included), and a resume reads them back and checks the hash, the
/// header, the count of rows and the checkpoint's version and fields first: a checkpoint
/// that does not match is refused, saying which file and field, never resumed from rows
/// that were edited, cut short or replaced. A resumed batch cuts the rows file back to the
/// checkpoint's length and goes on from there; the partial directory is removed once the
/// batch's outputs are committed.
///
/// A batch refused (a resume of a directory that holds no checkpoint, an output path that is
/// a file, ...) leaves the output directory as it was: it creates no directory and changes
/// no file, and one it created on the way is removed again.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ehs::io {

/// What makes two batches the same batch: (name, value) pairs such as ("seed", "5").
using BatchIdentity = std::vector<std::pair<std::string, std::string>>;

/// A batch refused before it changed anything (exit 2 on the command line): what() names the
/// file, and what is wrong with it.
class BatchRefused : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Another process holds the output directory's lock: it is writing a batch there.
class DirectoryLocked : public BatchRefused {
 public:
  using BatchRefused::BatchRefused;
};

/// A resume refused: the checkpoint's batch is not this one (what() says what differs), or
/// there is no checkpoint to resume.
class CheckpointMismatch : public BatchRefused {
 public:
  using BatchRefused::BatchRefused;
};

/// The output directory cannot hold the batch: it is a file, or it cannot be created or
/// written.
class OutputDirUnusable : public BatchRefused {
 public:
  using BatchRefused::BatchRefused;
};

/// The name of the partial directory inside an output directory.
inline constexpr const char* kPartialDirName = ".ehsctl-partial";
/// The name of the lock file inside an output directory (DirectoryLock).
inline constexpr const char* kLockFileName = ".ehsctl-lock";

/// One batch at a time in an output directory: an exclusive flock on DIR/.ehsctl-lock, taken
/// without waiting and held for the batch's life. Two batches writing one directory (two
/// resumes of it, or a fresh start into a directory a batch is writing) would interleave their
/// rows and checkpoints and lose the finished ones; the second is refused before it touches
/// anything. The lock file holds the holder's pid and host, for the refusal to name it.
///
/// The lock goes with the process (SIGKILL, a node failure): a lock file left behind is taken
/// by the next batch. A holder removes the file while it still holds the lock, and a taker
/// checks that the file it locked is still the one at the path, so that a removed file is
/// never locked by one process while another locks its successor.
class DirectoryLock {
 public:
  /// Takes the lock of `dir` (which must exist). Throws DirectoryLocked when another process
  /// holds it, OutputDirUnusable when the lock file cannot be made, std::runtime_error when
  /// the file system does not lock files.
  explicit DirectoryLock(const std::filesystem::path& dir);
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  /// Removes the lock file and releases the lock.
  ~DirectoryLock();

  /// Releases the lock now, removing the lock file or (`remove_file` false: a refused batch
  /// leaves the directory as it found it) leaving it with what it held before.
  void release(bool remove_file) noexcept;
  /// Whether the lock file was made by this lock (none was there).
  [[nodiscard]] bool created_file() const noexcept { return created_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool created_ = false;
  std::string previous_;  // what a lock file found there held
};

/// For a signal handler thread, just before the process exits: waits for a checkpoint being
/// written to be complete, stops every later write of the process's batches (they block), and
/// removes their lock files, so that an interrupted batch leaves only its checkpoint.
void abandon_batches();

/// A 64-bit FNV-1a hash, fed in pieces.
struct Fnv1a {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void update(std::string_view bytes) noexcept;
  /// As 16 hex digits.
  [[nodiscard]] std::string hex() const;
};

/// A 64-bit FNV-1a hash of `text`, as 16 hex digits: a scenario's identity from its TOML.
[[nodiscard]] std::string text_hash(std::string_view text);

class RowCheckpoint {
 public:
  /// Takes `out_dir`'s DirectoryLock, held until the checkpoint is destroyed, and starts the
  /// batch's rows file with `header` (replacing any earlier partial batch), creating `out_dir`
  /// if needed, or, with `resume`, reopens the partial batch of at most `total_rows` rows
  /// after checking its identity and its rows: throws DirectoryLocked when another batch is
  /// writing `out_dir`, CheckpointMismatch when there is no checkpoint (`out_dir` is not
  /// created), it differs or its files do not read as ehsctl wrote them, OutputDirUnusable
  /// when `out_dir` is not a directory or cannot be created or written, std::runtime_error
  /// when its files cannot be written.
  RowCheckpoint(const std::filesystem::path& out_dir, std::string rows_name, BatchIdentity identity,
                std::string_view header, std::size_t total_rows, bool resume);
  RowCheckpoint(const RowCheckpoint&) = delete;
  RowCheckpoint& operator=(const RowCheckpoint&) = delete;
  ~RowCheckpoint();

  /// Rows already complete when the batch was resumed (0 for a fresh one).
  [[nodiscard]] std::size_t resumed_rows() const noexcept { return resumed_rows_; }
  /// Rows of an unfinished batch that a fresh start replaced (0: there was none).
  [[nodiscard]] std::size_t replaced_rows() const noexcept { return replaced_rows_; }

  /// Appends one row (its text with its newline), the next in index order.
  void append(std::string_view row);
  /// Flushes the rows and records them in checkpoint.json, at most every `min_interval_s` of
  /// wall time unless `force`.
  void checkpoint(bool force = false, double min_interval_s = 0.5);

  /// The rows file (complete after a forced checkpoint).
  [[nodiscard]] const std::filesystem::path& rows_path() const noexcept { return rows_path_; }
  /// Closes the rows file and removes the partial directory: the batch's outputs are committed.
  /// The directory stays locked until the checkpoint is destroyed.
  void discard();

 private:
  void write_checkpoint();
  void start(std::string_view header);
  void reopen(const std::filesystem::path& out_dir, const std::string& rows_name, std::string_view header,
              std::size_t total_rows);

  std::unique_ptr<DirectoryLock> lock_;
  std::filesystem::path dir_;
  std::filesystem::path rows_path_;
  BatchIdentity identity_;
  std::FILE* rows_ = nullptr;
  std::size_t rows_written_ = 0;   // complete rows in the file
  std::size_t bytes_written_ = 0;  // bytes of the file, header included
  Fnv1a hash_;                     // of those bytes
  std::size_t resumed_rows_ = 0;
  std::size_t replaced_rows_ = 0;
  double last_checkpoint_s_ = -1e300;
};

}  // namespace ehs::io

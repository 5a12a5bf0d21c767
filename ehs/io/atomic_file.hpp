#pragma once
/// \file Atomic output files: written under a temporary name in the target's directory and
/// renamed over the target only by commit(). A run that fails or is interrupted leaves no
/// file that looks complete.

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace ehs::io {

class AtomicFile {
 public:
  /// Opens "<dir>/.<name>.tmp-<pid>" for writing; throws std::runtime_error naming the path.
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless commit() succeeded.
  ~AtomicFile();

  void write(std::string_view bytes);
  /// Starts writing what was written so far to the disk, without waiting for it (Linux:
  /// sync_file_range; elsewhere a no-op), so that commit()'s fsync has less left to wait for.
  /// Called every few MiB, it lets a long file's writeback overlap the work that produces it.
  void start_writeback();
  /// Writes `bytes` over the file's first bytes (a header whose length was reserved, such as a
  /// row count known only at the end); the file's end stays where it was.
  void overwrite_start(std::string_view bytes);
  /// Flushes, closes and renames onto the target; throws std::runtime_error on failure.
  void commit();

  [[nodiscard]] const std::filesystem::path& target() const noexcept { return target_; }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::FILE* f_ = nullptr;
  bool committed_ = false;
};

/// Throws std::runtime_error "WHAT PATH: the reason of errno `err`" (a failed file operation).
[[noreturn]] void throw_io_error(const std::string& what, const std::filesystem::path& p, int err);

/// Writes `bytes` to `target` atomically.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

/// Why `dir` cannot be written into, "" when it can: it (or the nearest folder that exists
/// above it, where it would be made) is not a directory, or is not writable. Creates nothing,
/// so a command can refuse before it does any work and leave nothing behind.
[[nodiscard]] std::string why_unwritable_directory(const std::filesystem::path& dir);

/// Why a file cannot be written at `file`, "" when it can: it is a directory, its folder does
/// not exist or is not a directory, or the folder is not writable. Creates nothing.
[[nodiscard]] std::string why_unwritable_file(const std::filesystem::path& file);

/// Whether `a` and `b` name the same file (through "..", links or a relative path), whether
/// or not it exists yet.
[[nodiscard]] bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Creates `dir` if needed and proves it writable by creating and removing a probe file.
/// Throws std::runtime_error naming the directory and the reason.
void ensure_writable_directory(const std::filesystem::path& dir);

}  // namespace ehs::io

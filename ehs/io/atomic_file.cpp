#include "ehs/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace ehs::io {

namespace fs = std::filesystem;

void throw_io_error(const std::string& what, const fs::path& p, int err) {
  throw std::runtime_error(what + " " + p.string() + ": " + std::strerror(err));
}

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  // Built with append() rather than operator+: GCC 12 raises a false -Wrestrict on the latter.
  std::string name(".");
  name.append(target_.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  temp_ = dir / name;
  f_ = std::fopen(temp_.c_str(), "wb");
  if (f_ == nullptr) throw_io_error("cannot create", temp_, errno);
}

AtomicFile::~AtomicFile() {
  if (f_ != nullptr) std::fclose(f_);
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::write(std::string_view bytes) {
  if (f_ == nullptr) throw std::logic_error("AtomicFile::write after commit");
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) {
    throw_io_error("cannot write", temp_, errno);
  }
}

void AtomicFile::start_writeback() {
  if (f_ == nullptr) throw std::logic_error("AtomicFile::start_writeback after commit");
  if (std::fflush(f_) != 0) throw_io_error("cannot write", temp_, errno);
#ifdef __linux__
  // Advice only: an error of the writeback it starts is reported again by commit()'s fsync.
  (void)::sync_file_range(::fileno(f_), 0, 0, SYNC_FILE_RANGE_WRITE);
#endif
}

void AtomicFile::overwrite_start(std::string_view bytes) {
  if (f_ == nullptr) throw std::logic_error("AtomicFile::overwrite_start after commit");
  if (std::fflush(f_) != 0) throw_io_error("cannot write", temp_, errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pwrite(::fileno(f_), bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_io_error("cannot write", temp_, errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::commit() {
  if (f_ == nullptr) throw std::logic_error("AtomicFile::commit twice");
  const bool ok = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  const int err = errno;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) throw_io_error("cannot write", temp_, err);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw_io_error("cannot rename onto", target_, ec.value());
  committed_ = true;
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  AtomicFile f(target);
  f.write(bytes);
  f.commit();
}

std::string why_unwritable_directory(const fs::path& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  if (ec) return ec.message();
  // The nearest folder that exists: the directory itself, or where it would be made.
  while (!fs::exists(fs::symlink_status(p, ec)) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec)) {
    return p == fs::absolute(dir, ec) ? p.string() + " is not a directory"
                                      : p.string() + " is not a directory, so " + dir.string() + " cannot be made in it";
  }
  if (::access(p.c_str(), W_OK | X_OK) != 0) return p.string() + " is not writable";
  return "";
}

std::string why_unwritable_file(const fs::path& file) {
  std::error_code ec;
  if (file.empty()) return "the file name is empty";
  if (fs::is_directory(file, ec)) return file.string() + " is a directory, not a file";
  const fs::path folder = file.has_parent_path() ? file.parent_path() : fs::path(".");
  if (!fs::exists(folder, ec)) return "its folder " + folder.string() + " does not exist";
  if (!fs::is_directory(folder, ec)) return folder.string() + " is not a directory";
  if (::access(folder.c_str(), W_OK | X_OK) != 0) return "its folder " + folder.string() + " is not writable";
  if (fs::exists(file, ec) && ::access(file.c_str(), W_OK) != 0) return file.string() + " is not writable";
  return "";
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::equivalent(a, b, ec) && !ec) return true;
  // Not both existing yet: compare where they would be.
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return ca == cb;
}

void ensure_writable_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw_io_error("cannot create output directory", dir, ec.value());
  if (!fs::is_directory(dir)) throw_io_error("output path is not a directory:", dir, ENOTDIR);
  std::string name(".ehsctl-probe-");
  name.append(std::to_string(::getpid()));
  const fs::path probe = dir / name;
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) throw_io_error("cannot write in output directory", dir, errno);
  std::fclose(f);
  fs::remove(probe, ec);
}

}  // namespace ehs::io

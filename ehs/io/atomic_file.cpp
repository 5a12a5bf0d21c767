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

namespace {
[[noreturn]] void io_error(const std::string& what, const fs::path& p, int err) {
  throw std::runtime_error(what + " " + p.string() + ": " + std::strerror(err));
}
}  // namespace

AtomicFile::AtomicFile(fs::path target) : target_(std::move(target)) {
  const fs::path dir = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  // Built with append() rather than operator+: GCC 12 raises a false -Wrestrict on the latter.
  std::string name(".");
  name.append(target_.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  temp_ = dir / name;
  f_ = std::fopen(temp_.c_str(), "wb");
  if (f_ == nullptr) io_error("cannot create", temp_, errno);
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
    io_error("cannot write", temp_, errno);
  }
}

void AtomicFile::start_writeback() {
  if (f_ == nullptr) throw std::logic_error("AtomicFile::start_writeback after commit");
  if (std::fflush(f_) != 0) io_error("cannot write", temp_, errno);
#ifdef __linux__
  // Advice only: an error of the writeback it starts is reported again by commit()'s fsync.
  (void)::sync_file_range(::fileno(f_), 0, 0, SYNC_FILE_RANGE_WRITE);
#endif
}

void AtomicFile::overwrite_start(std::string_view bytes) {
  if (f_ == nullptr) throw std::logic_error("AtomicFile::overwrite_start after commit");
  if (std::fflush(f_) != 0) io_error("cannot write", temp_, errno);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pwrite(::fileno(f_), bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
    if (n < 0) {
      if (errno == EINTR) continue;
      io_error("cannot write", temp_, errno);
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
  if (!ok || !closed) io_error("cannot write", temp_, err);
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) io_error("cannot rename onto", target_, ec.value());
  committed_ = true;
}

void write_file_atomically(const fs::path& target, std::string_view bytes) {
  AtomicFile f(target);
  f.write(bytes);
  f.commit();
}

void ensure_writable_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) io_error("cannot create output directory", dir, ec.value());
  if (!fs::is_directory(dir)) io_error("output path is not a directory:", dir, ENOTDIR);
  std::string name(".ehsctl-probe-");
  name.append(std::to_string(::getpid()));
  const fs::path probe = dir / name;
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) io_error("cannot write in output directory", dir, errno);
  std::fclose(f);
  fs::remove(probe, ec);
}

}  // namespace ehs::io

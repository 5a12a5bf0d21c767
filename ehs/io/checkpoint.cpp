#include "ehs/io/checkpoint.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/io/atomic_file.hpp"

namespace ehs::io {

namespace fs = std::filesystem;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

[[noreturn]] void io_error(const std::string& what, const fs::path& p, int err) {
  throw std::runtime_error(fmt::format("{} {}: {}", what, p.string(), std::strerror(err)));
}

// Removes the directories a refused batch created (outermost first), and what it put in them.
void remove_created(const std::vector<fs::path>& created) {
  std::error_code ec;
  if (!created.empty()) fs::remove_all(created.front(), ec);
}

// The lock files this process holds, and the lock that every write of a batch (rows,
// checkpoint, removal of the partial directory, of a lock file) is made under, so that
// abandon_batches() finds no write half done and lets none happen after it.
std::mutex& batch_mutex() {
  static std::mutex m;
  return m;
}
std::set<fs::path>& held_locks() {  // guarded by batch_mutex()
  static std::set<fs::path> s;
  return s;
}

std::string host_name() {
  char buf[HOST_NAME_MAX + 1] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

// "another ehsctl (pid 123 on node7)", as far as the holder's lock file says.
std::string holder(int fd) {
  char buf[256] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::istringstream in(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0));
  long pid = 0;
  std::string host;
  if (!(in >> pid) || pid <= 0) return "another ehsctl";
  in >> host;
  return fmt::format("another ehsctl (pid {}{})", pid, host.empty() || host == host_name() ? "" : " on " + host);
}

}  // namespace

DirectoryLock::DirectoryLock(const fs::path& dir) : path_(dir / kLockFileName) {
  // A lock file removed by its holder between our open() and flock() is not the one at the
  // path any more: open again.
  for (int attempt = 0;; ++attempt) {
    created_ = true;
    int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0 && errno == EEXIST) {
      created_ = false;
      fd = ::open(path_.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW);
      if (fd < 0 && errno == ENOENT && attempt < 100) continue;
    }
    if (fd < 0) {
      const int err = errno;
      throw OutputDirUnusable(fmt::format("{}: cannot open the lock file {}: {}", dir.string(), path_.string(),
                                          err == ELOOP ? "it is a symbolic link" : std::strerror(err)));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        const std::string who = holder(fd);
        ::close(fd);
        throw DirectoryLocked(fmt::format("{} is writing {}: one batch at a time may write a directory. Wait for it "
                                          "to end, or stop it (its finished rows are kept for --resume)",
                                          who, dir.string()));
      }
      ::close(fd);
      throw std::runtime_error(fmt::format("cannot lock {}: {}; without a lock ehsctl cannot make sure that no other "
                                           "batch writes {}",
                                           path_.string(), std::strerror(err), dir.string()));
    }
    struct stat held {};
    struct stat at_path {};
    if (::fstat(fd, &held) == 0 && ::lstat(path_.c_str(), &at_path) == 0 && held.st_dev == at_path.st_dev &&
        held.st_ino == at_path.st_ino) {
      fd_ = fd;
      break;
    }
    ::close(fd);
    if (attempt >= 100) throw std::runtime_error(fmt::format("cannot lock {}: it keeps being replaced", path_.string()));
  }
  // Who holds it, for a refusal to say; a lock file without it is still a lock. What a lock
  // file left by a killed batch said is put back if this batch is refused.
  if (!created_) {
    char buf[256] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf, 0);
    previous_.assign(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  }
  const std::string me = fmt::format("{} {}\n", ::getpid(), host_name());
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, me.data(), me.size(), 0);
  const std::lock_guard<std::mutex> lock(batch_mutex());
  held_locks().insert(path_);
}

DirectoryLock::~DirectoryLock() { release(true); }

void DirectoryLock::release(bool remove_file) noexcept {
  if (fd_ < 0) return;
  const std::lock_guard<std::mutex> lock(batch_mutex());
  if (remove_file) {
    ::unlink(path_.c_str());  // while it is still held
  } else if (!created_ && ::ftruncate(fd_, 0) == 0) {
    (void)!::pwrite(fd_, previous_.data(), previous_.size(), 0);
  }
  ::close(fd_);
  fd_ = -1;
  held_locks().erase(path_);
}

void abandon_batches() {
  // Never unlocked: the process is about to exit, and no batch may write after this.
  batch_mutex().lock();
  for (const auto& p : held_locks()) ::unlink(p.c_str());
}

std::string text_hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return fmt::format("{:016x}", h);
}

namespace {

// Makes sure `out_dir` is a directory this process can write in: for a resume it must be
// there already (nothing is created); for a fresh start it is created with the folders above
// it, which are listed in `created`, outermost first, so that a refused batch can remove them.
void prepare_directory(const fs::path& out_dir, bool resume, std::vector<fs::path>& created) {
  std::error_code ec;
  const fs::file_status st = fs::status(out_dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw OutputDirUnusable(fmt::format("{} {}: it is a file, not a directory; give a directory", resume ? "--resume" : "--out",
                                        out_dir.string()));
  }
  if (resume) {
    if (!fs::exists(st)) {
      throw CheckpointMismatch(fmt::format("--resume {}: no such directory, so no checkpoint of an unfinished batch "
                                           "there; start the batch with --out {}",
                                           out_dir.string(), out_dir.string()));
    }
  } else if (!fs::exists(st)) {
    fs::path prefix;
    for (const auto& part : out_dir.lexically_normal()) {
      prefix /= part;
      if (part.empty() || fs::exists(fs::symlink_status(prefix, ec))) continue;
      if (!fs::create_directory(prefix, ec) && ec) {
        remove_created(created);
        throw OutputDirUnusable(fmt::format("--out {}: cannot create {}: {}", out_dir.string(), prefix.string(),
                                            ec.message()));
      }
      created.push_back(prefix);
    }
  }
  if (::access(out_dir.c_str(), W_OK | X_OK) != 0) {
    const int err = errno;
    remove_created(created);
    throw OutputDirUnusable(fmt::format("{} {}: cannot write in it: {}", resume ? "--resume" : "--out",
                                        out_dir.string(), std::strerror(err)));
  }
}

}  // namespace

RowCheckpoint::RowCheckpoint(const fs::path& out_dir, std::string rows_name, BatchIdentity identity,
                             std::string_view header, bool resume)
    : dir_(out_dir / kPartialDirName), rows_path_(dir_ / rows_name), identity_(std::move(identity)) {
  std::vector<fs::path> created;
  prepare_directory(out_dir, resume, created);
  try {
    lock_ = std::make_unique<DirectoryLock>(out_dir);
    if (resume) {
      reopen(out_dir);
    } else {
      start(header);
    }
  } catch (...) {
    if (rows_ != nullptr) std::fclose(rows_);
    rows_ = nullptr;
    remove_created(created);  // the lock file with it, still held
    // A lock file found there is left as it was; one made here goes.
    if (lock_) lock_->release(created.empty() && lock_->created_file());
    throw;
  }
}

void RowCheckpoint::reopen(const fs::path& out_dir) {
  const fs::path json_path = dir_ / "checkpoint.json";
  std::ifstream in(json_path);
  if (!in) {
    throw CheckpointMismatch(fmt::format("--resume {}: no checkpoint of an unfinished batch there ({} is missing)",
                                         out_dir.string(), json_path.string()));
  }
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception&) {
    throw CheckpointMismatch(fmt::format("--resume {}: {} is not a checkpoint ehsctl wrote", out_dir.string(),
                                         json_path.string()));
  }
  std::string differs;
  for (const auto& [key, value] : identity_) {
    const auto it = j["identity"].find(key);
    const std::string was = it == j["identity"].end() || !it->is_string() ? "(none)" : it->get<std::string>();
    if (was != value) {
      differs += fmt::format("{}{}: the checkpoint's batch has {}, this one {}", differs.empty() ? "" : "; ", key,
                             was, value);
    }
  }
  if (!differs.empty()) {
    throw CheckpointMismatch(fmt::format("--resume {}: not the same batch: {}. Resume with the same scenario, "
                                         "overrides, seed and run count, or start it afresh with --out",
                                         out_dir.string(), differs));
  }
  resumed_rows_ = j.value("rows", std::size_t{0});
  bytes_written_ = j.value("bytes", std::size_t{0});
  std::error_code ec;
  const auto size = fs::file_size(rows_path_, ec);
  if (ec || size < bytes_written_) {
    throw CheckpointMismatch(fmt::format("--resume {}: {} holds fewer bytes than its checkpoint counts; start the "
                                         "batch afresh with --out",
                                         out_dir.string(), rows_path_.string()));
  }
  // Rows past the checkpoint may be cut short: they are run again.
  fs::resize_file(rows_path_, bytes_written_, ec);
  if (ec) io_error("cannot truncate", rows_path_, ec.value());
  rows_written_ = resumed_rows_;
  rows_ = std::fopen(rows_path_.c_str(), "ab");
  if (rows_ == nullptr) io_error("cannot open", rows_path_, errno);
}

void RowCheckpoint::start(std::string_view header) {
  const fs::path json_path = dir_ / "checkpoint.json";
  if (std::ifstream old(json_path); old) {
    try {
      nlohmann::json j;
      old >> j;
      replaced_rows_ = j.value("rows", std::size_t{0});
    } catch (const nlohmann::json::exception&) {
      replaced_rows_ = 0;
    }
  }
  std::error_code ec;
  fs::remove_all(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) io_error("cannot create", dir_, ec.value());
  rows_ = std::fopen(rows_path_.c_str(), "wb");
  if (rows_ == nullptr) io_error("cannot create", rows_path_, errno);
  append(header);
  rows_written_ = 0;  // the header is not a row
  checkpoint(true);
}

RowCheckpoint::~RowCheckpoint() {
  const std::lock_guard<std::mutex> lock(batch_mutex());
  if (rows_ != nullptr) std::fclose(rows_);
}

void RowCheckpoint::append(std::string_view row) {
  const std::lock_guard<std::mutex> lock(batch_mutex());
  if (std::fwrite(row.data(), 1, row.size(), rows_) != row.size()) io_error("cannot write", rows_path_, errno);
  bytes_written_ += row.size();
  ++rows_written_;
}

void RowCheckpoint::checkpoint(bool force, double min_interval_s) {
  const double t = now_s();
  if (!force && t - last_checkpoint_s_ < min_interval_s) return;
  last_checkpoint_s_ = t;
  const std::lock_guard<std::mutex> lock(batch_mutex());
  if (std::fflush(rows_) != 0 || ::fdatasync(::fileno(rows_)) != 0) io_error("cannot write", rows_path_, errno);
  write_checkpoint();
}

void RowCheckpoint::write_checkpoint() {
  nlohmann::json id = nlohmann::json::object();
  for (const auto& [k, v] : identity_) id[k] = v;
  const nlohmann::json j = {{"version", 1}, {"identity", id}, {"rows", rows_written_}, {"bytes", bytes_written_}};
  write_file_atomically(dir_ / "checkpoint.json", j.dump(2) + "\n");
}

void RowCheckpoint::discard() {
  const std::lock_guard<std::mutex> lock(batch_mutex());
  if (rows_ != nullptr) std::fclose(rows_);
  rows_ = nullptr;
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

}  // namespace ehs::io

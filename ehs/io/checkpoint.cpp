#include "ehs/io/checkpoint.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "ehs/io/atomic_file.hpp"

namespace ehs::io {

namespace fs = std::filesystem;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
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
      // One left by another user's killed batch locks as well read-only (only its text,
      // who holds it, cannot be written).
      if (fd < 0 && errno == EACCES) fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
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

void Fnv1a::update(std::string_view bytes) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
}

std::string Fnv1a::hex() const { return fmt::format("{:016x}", h); }

std::string text_hash(std::string_view text) {
  Fnv1a h;
  h.update(text);
  return h.hex();
}

namespace {

constexpr int kCheckpointVersion = 2;

// A JSON value or a line of text as a message quotes it: at most 60 characters.
std::string clipped(const std::string& text) {
  return text.size() <= 60 ? text : text.substr(0, 57) + "...";
}

// What a path that should be a regular file is instead, or "" when it is one (or missing).
std::string not_a_file(const fs::file_status& st) {
  if (fs::is_symlink(st)) return "a symbolic link";
  if (fs::is_directory(st)) return "a directory";
  if (fs::exists(st) && !fs::is_regular_file(st)) return "not a regular file";
  return "";
}

// The text of checkpoint.json; throws CheckpointMismatch when it is not a regular file that
// this process can read (a checkpoint ehsctl wrote is small: more than 16 MiB is not one).
std::string read_checkpoint_text(const fs::path& p, const std::string& where) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    throw CheckpointMismatch(fmt::format("{}: cannot read the checkpoint {}: {}", where, p.string(), std::strerror(errno)));
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw CheckpointMismatch(fmt::format("{}: cannot read the checkpoint {}: {}", where, p.string(), std::strerror(err)));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > (16U << 20)) {
      ::close(fd);
      throw CheckpointMismatch(fmt::format("{}: {} is not a checkpoint ehsctl wrote: it is larger than 16 MiB", where,
                                           p.string()));
    }
  }
  ::close(fd);
  return text;
}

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
                             std::string_view header, std::size_t total_rows, bool resume)
    : dir_(out_dir / kPartialDirName), rows_path_(dir_ / rows_name), identity_(std::move(identity)) {
  std::vector<fs::path> created;
  prepare_directory(out_dir, resume, created);
  try {
    lock_ = std::make_unique<DirectoryLock>(out_dir);
    if (resume) {
      reopen(out_dir, rows_name, header, total_rows);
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

void RowCheckpoint::reopen(const fs::path& out_dir, const std::string& rows_name, std::string_view header,
                           std::size_t total_rows) {
  // Everything is read and checked before anything is changed: a resume refused leaves the
  // directory as it was, its finished rows with it.
  const std::string where = "--resume " + out_dir.string();
  const fs::path json_path = dir_ / "checkpoint.json";
  std::error_code ec;
  const fs::file_status partial = fs::symlink_status(dir_, ec);
  if (!fs::exists(partial)) {
    const fs::path finished = out_dir / rows_name;
    if (fs::exists(finished)) {
      throw CheckpointMismatch(fmt::format("{}: no checkpoint of an unfinished batch there: the batch in it has "
                                           "finished ({} is its output), and nothing is left to resume",
                                           where, finished.string()));
    }
    throw CheckpointMismatch(fmt::format("{}: no checkpoint of an unfinished batch there ({} is missing)", where,
                                         json_path.string()));
  }
  if (!fs::is_directory(partial) || fs::is_symlink(partial)) {
    throw CheckpointMismatch(fmt::format("{}: {} is {}, not the directory ehsctl keeps a batch's checkpoint in", where,
                                         dir_.string(), fs::is_symlink(partial) ? "a symbolic link" : "a file"));
  }
  const fs::file_status json_st = fs::symlink_status(json_path, ec);
  if (!fs::exists(json_st)) {
    throw CheckpointMismatch(fmt::format("{}: no checkpoint of an unfinished batch there ({} is missing)", where,
                                         json_path.string()));
  }
  if (const std::string what = not_a_file(json_st); !what.empty()) {
    throw CheckpointMismatch(fmt::format("{}: {} is {}, not the checkpoint ehsctl wrote", where, json_path.string(), what));
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_checkpoint_text(json_path, where));
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointMismatch(fmt::format("{}: {} is not a checkpoint ehsctl wrote: it does not read as JSON ({})", where,
                                         json_path.string(), e.what()));
  }
  if (!j.is_object()) {
    throw CheckpointMismatch(fmt::format("{}: {} is not a checkpoint ehsctl wrote: it is {}, not a JSON object", where,
                                         json_path.string(), clipped(j.dump())));
  }
  // A field's value, or the refusal naming the file, the field, its value and what it must be.
  const auto field = [&](const char* name, const std::string& expected,
                         const std::function<bool(const nlohmann::json&)>& valid) -> const nlohmann::json& {
    const auto it = j.find(name);
    if (it == j.end()) {
      throw CheckpointMismatch(fmt::format("{}: {}: \"{}\" is missing; a checkpoint ehsctl writes has {}", where,
                                           json_path.string(), name, expected));
    }
    if (!valid(*it)) {
      throw CheckpointMismatch(fmt::format("{}: {}: \"{}\" is {}; expected {}", where, json_path.string(), name,
                                           clipped(it->dump()), expected));
    }
    return *it;
  };
  field("version", fmt::format("{} (the checkpoints this ehsctl writes; one of another version cannot be resumed)",
                               kCheckpointVersion),
        [](const nlohmann::json& v) { return v.is_number_integer() && v.get<std::int64_t>() == kCheckpointVersion; });
  const auto& id = field("identity", "an object of the batch's identity",
                         [](const nlohmann::json& v) { return v.is_object(); });
  std::string differs;
  for (const auto& [key, value] : identity_) {
    const auto it = id.find(key);
    const std::string was = it == id.end() || !it->is_string() ? "(none)" : it->get<std::string>();
    if (was != value) {
      differs += fmt::format("{}{}: the checkpoint's batch has {}, this one {}", differs.empty() ? "" : "; ", key,
                             was, value);
    }
  }
  if (!differs.empty()) {
    throw CheckpointMismatch(fmt::format("{}: not the same batch: {}. Resume with the same scenario, "
                                         "overrides, seed and run count, or start it afresh with --out",
                                         where, differs));
  }
  const auto rows = field("rows", fmt::format("the number of finished rows, a whole number from 0 to the batch's {}",
                                              total_rows),
                          [&](const nlohmann::json& v) {
                            return v.is_number_unsigned() && v.get<std::uint64_t>() <= total_rows;
                          }).get<std::size_t>();
  const auto bytes = field("bytes", fmt::format("the length of the finished rows, a whole number of bytes from the "
                                                "header's {}",
                                                header.size()),
                           [&](const nlohmann::json& v) {
                             return v.is_number_unsigned() && v.get<std::uint64_t>() >= header.size() &&
                                    v.get<std::uint64_t>() < (std::uint64_t{1} << 62);
                           }).get<std::size_t>();
  const auto want_hash = field("rows_hash", "the hash of the finished rows, 16 hex digits", [](const nlohmann::json& v) {
                           return v.is_string() && v.get<std::string>().size() == 16 &&
                                  v.get<std::string>().find_first_not_of("0123456789abcdef") == std::string::npos;
                         }).get<std::string>();

  // The rows file: ehsctl's own, holding at least the finished rows, and those as it wrote them.
  const fs::file_status rows_st = fs::symlink_status(rows_path_, ec);
  if (!fs::exists(rows_st)) {
    throw CheckpointMismatch(fmt::format("{}: {} is missing, and {} counts {} finished rows in it", where,
                                         rows_path_.string(), json_path.string(), rows));
  }
  if (const std::string what = not_a_file(rows_st); !what.empty()) {
    throw CheckpointMismatch(fmt::format("{}: {} is {}, not the rows file ehsctl wrote", where, rows_path_.string(), what));
  }
  if (::access(dir_.c_str(), W_OK | X_OK) != 0) {
    throw CheckpointMismatch(fmt::format("{}: cannot write in {}: {}", where, dir_.string(), std::strerror(errno)));
  }
  const int fd = ::open(rows_path_.c_str(), O_RDWR | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    throw CheckpointMismatch(fmt::format("{}: cannot open {} to go on writing it: {}", where, rows_path_.string(),
                                         std::strerror(errno)));
  }
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw_io_error("cannot read", rows_path_, errno);
    if (static_cast<std::uint64_t>(st.st_size) < bytes) {
      throw CheckpointMismatch(fmt::format("{}: {} holds {} bytes, fewer than the {} of finished rows that {} counts "
                                           "(\"bytes\"): the finished rows were cut short",
                                           where, rows_path_.string(), st.st_size, bytes, json_path.string()));
    }
    Fnv1a hash;
    std::size_t lines = 0;
    std::string first_line;
    bool first_line_done = false;
    char last = '\n';
    std::vector<char> buf(1U << 20);
    for (std::size_t at = 0; at < bytes;) {
      const ssize_t n = ::pread(fd, buf.data(), std::min(buf.size(), bytes - at), static_cast<off_t>(at));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw_io_error("cannot read", rows_path_, errno);
      if (n == 0) {
        throw CheckpointMismatch(fmt::format("{}: {} ends after {} bytes, before the {} that {} counts", where,
                                             rows_path_.string(), at, bytes, json_path.string()));
      }
      const std::string_view chunk(buf.data(), static_cast<std::size_t>(n));
      hash.update(chunk);
      lines += static_cast<std::size_t>(std::count(chunk.begin(), chunk.end(), '\n'));
      if (!first_line_done) {
        const auto nl = chunk.find('\n');
        first_line.append(chunk.substr(0, nl == std::string_view::npos ? chunk.size() : nl + 1));
        first_line_done = nl != std::string_view::npos || first_line.size() > header.size();
      }
      last = chunk.back();
      at += static_cast<std::size_t>(n);
    }
    if (first_line != header) {
      throw CheckpointMismatch(fmt::format("{}: {} begins with the header '{}', and this batch writes '{}'", where,
                                           rows_path_.string(), clipped(first_line.substr(0, first_line.find('\n'))),
                                           clipped(std::string(header.substr(0, header.find('\n'))))));
    }
    if (hash.hex() != want_hash) {
      throw CheckpointMismatch(fmt::format("{}: {}: its first {} bytes, the finished rows, hash to {}, and {} has "
                                           "\"rows_hash\": \"{}\": the rows were changed after ehsctl wrote them",
                                           where, rows_path_.string(), bytes, hash.hex(), json_path.string(), want_hash));
    }
    if (last != '\n' || lines != rows + 1) {
      throw CheckpointMismatch(fmt::format("{}: {}: its first {} bytes hold {} rows after the header{}, and {} has "
                                           "\"rows\": {}",
                                           where, rows_path_.string(), bytes, lines - 1,
                                           last == '\n' ? "" : " and the start of another", json_path.string(), rows));
    }
    // Rows past the checkpoint may be cut short: they are run again.
    if (::ftruncate(fd, static_cast<off_t>(bytes)) != 0) throw_io_error("cannot truncate", rows_path_, errno);
    rows_ = ::fdopen(fd, "ab");
    if (rows_ == nullptr) throw_io_error("cannot open", rows_path_, errno);
    hash_ = hash;
  } catch (...) {
    if (rows_ == nullptr) ::close(fd);
    throw;
  }
  resumed_rows_ = rows;
  rows_written_ = rows;
  bytes_written_ = bytes;
}

void RowCheckpoint::start(std::string_view header) {
  // An unfinished batch replaced is said with its count of rows, when its checkpoint reads.
  const fs::path json_path = dir_ / "checkpoint.json";
  std::error_code ec;
  if (fs::is_regular_file(fs::symlink_status(json_path, ec))) {
    try {
      const nlohmann::json j = nlohmann::json::parse(read_checkpoint_text(json_path, json_path.string()));
      if (j.is_object() && j.contains("rows") && j["rows"].is_number_unsigned()) replaced_rows_ = j["rows"].get<std::size_t>();
    } catch (const std::exception&) {
      replaced_rows_ = 0;
    }
  }
  fs::remove_all(dir_, ec);
  fs::create_directories(dir_, ec);
  if (ec) throw_io_error("cannot create", dir_, ec.value());
  rows_ = std::fopen(rows_path_.c_str(), "wbe");
  if (rows_ == nullptr) throw_io_error("cannot create", rows_path_, errno);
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
  if (std::fwrite(row.data(), 1, row.size(), rows_) != row.size()) throw_io_error("cannot write", rows_path_, errno);
  hash_.update(row);
  bytes_written_ += row.size();
  ++rows_written_;
}

void RowCheckpoint::checkpoint(bool force, double min_interval_s) {
  const double t = now_s();
  if (!force && t - last_checkpoint_s_ < min_interval_s) return;
  last_checkpoint_s_ = t;
  const std::lock_guard<std::mutex> lock(batch_mutex());
  if (std::fflush(rows_) != 0 || ::fdatasync(::fileno(rows_)) != 0) throw_io_error("cannot write", rows_path_, errno);
  write_checkpoint();
}

void RowCheckpoint::write_checkpoint() {
  nlohmann::json id = nlohmann::json::object();
  for (const auto& [k, v] : identity_) id[k] = v;
  const nlohmann::json j = {{"version", kCheckpointVersion}, {"identity", id},         {"rows", rows_written_},
                            {"bytes", bytes_written_},         {"rows_hash", hash_.hex()}};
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

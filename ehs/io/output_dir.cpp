#include "ehs/io/output_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

#include "ehs/io/atomic_file.hpp"

namespace ehs::io {

namespace fs = std::filesystem;

namespace {

// The staging directories not yet committed, and the lock a commit holds while it moves files,
// so that an interruption never lands between two moves of one set.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
// A staging directory not yet committed: its target, and the topmost folder made for it.
struct Pending {
  fs::path stage, target, created;
  bool operator<(const Pending& o) const { return stage < o.stage; }
};
std::set<Pending>& registry() {
  static std::set<Pending> r;
  return r;
}
bool g_abandoned = false;  // guarded by registry_mutex()
std::atomic<unsigned> g_counter{0};

[[noreturn]] void fail(const std::string& what, const fs::path& p, const std::error_code& ec) {
  throw std::runtime_error(what + " " + p.string() + ": " + ec.message());
}

// A manifest line is kept only when it names a plain relative path inside the directory.
bool safe_relative(const std::string& rel) {
  if (rel.empty() || rel.front() == '/') return false;
  for (const auto& part : fs::path(rel)) {
    if (part == ".." || part == ".") return false;
  }
  return true;
}

std::vector<std::string> read_manifest(const fs::path& dir) {
  std::vector<std::string> out;
  std::ifstream in(dir / kManifestName);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() != '#' && safe_relative(line)) out.push_back(line);
  }
  return out;
}

// Removes `dir` and the empty folders above it, up to (not including) `root`.
void remove_empty_parents(fs::path dir, const fs::path& root) {
  std::error_code ec;
  while (!dir.empty() && dir != root && dir.lexically_relative(root).native().rfind("..", 0) != 0) {
    if (!fs::is_directory(dir, ec) || !fs::is_empty(dir, ec)) return;
    fs::remove(dir, ec);
    if (ec) return;
    dir = dir.parent_path();
  }
}

}  // namespace

OutputDir::OutputDir(fs::path dir) : target_(std::move(dir)) {
  // The topmost folder this makes, so that a set never committed leaves no empty folder behind.
  {
    std::error_code ec;  // symlink_status sets it for a path that does not exist: not an error here
    fs::path p = fs::absolute(target_, ec).lexically_normal();
    while (!p.empty() && !fs::exists(fs::symlink_status(p, ec)) && p.has_parent_path() && p != p.parent_path()) {
      created_ = p;
      p = p.parent_path();
    }
  }
  ensure_writable_directory(target_);
  // A staging directory left by a process that was killed outright (SIGKILL, a power cut) is
  // removed by the next command into the same directory.
  std::error_code ec0;
  for (auto it = fs::directory_iterator(target_, ec0); !ec0 && it != fs::directory_iterator(); it.increment(ec0)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(".ehsctl-stage-", 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + 14, nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ec1;
      fs::remove_all(it->path(), ec1);
    }
  }
  stage_ = target_ / (".ehsctl-stage-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++));
  std::error_code ec;
  fs::remove_all(stage_, ec);
  fs::create_directory(stage_, ec);
  if (ec) fail("cannot create a staging directory in", target_, ec);
  const std::lock_guard<std::mutex> lock(registry_mutex());
  registry().insert({stage_, target_, created_});
}

OutputDir::~OutputDir() {
  std::error_code ec;
  {
    const std::lock_guard<std::mutex> lock(registry_mutex());
    registry().erase({stage_, {}, {}});
  }
  if (committed_) return;
  fs::remove_all(stage_, ec);
  if (!created_.empty()) remove_empty_parents(fs::absolute(target_, ec).lexically_normal(), created_.parent_path());
}

void OutputDir::commit() {
  if (committed_) throw std::logic_error("OutputDir::commit twice");
  const std::lock_guard<std::mutex> lock(registry_mutex());
  if (g_abandoned) throw std::runtime_error("interrupted: the outputs in " + target_.string() + " are not written");
  std::error_code ec;
  std::vector<std::string> files;
  for (auto it = fs::recursive_directory_iterator(stage_, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_regular_file(ec)) files.push_back(it->path().lexically_relative(stage_).generic_string());
  }
  if (ec) fail("cannot list the staged outputs in", stage_, ec);
  std::sort(files.begin(), files.end());

  // Move each file in, keeping what it replaces under the stage's backup folder until the
  // whole set is in.
  const fs::path backup = stage_ / ".replaced";
  struct Moved {
    std::string rel;
    bool had_old;
  };
  std::vector<Moved> moved;
  const auto roll_back = [&] {
    std::error_code e2;
    for (auto m = moved.rbegin(); m != moved.rend(); ++m) {
      if (m->had_old) {
        fs::rename(backup / m->rel, target_ / m->rel, e2);
      } else {
        fs::remove(target_ / m->rel, e2);
        remove_empty_parents((target_ / m->rel).parent_path(), target_);
      }
    }
  };
  for (const auto& rel : files) {
    const fs::path to = target_ / rel;
    fs::create_directories(to.parent_path(), ec);
    if (ec) {
      roll_back();
      fail("cannot create", to.parent_path(), ec);
    }
    const bool had_old = fs::exists(fs::symlink_status(to, ec));
    if (had_old) {
      if (fs::is_directory(fs::symlink_status(to, ec))) {
        roll_back();
        fail("cannot write the output file over the directory", to, std::make_error_code(std::errc::is_a_directory));
      }
      fs::create_directories((backup / rel).parent_path(), ec);
      if (!ec) fs::rename(to, backup / rel, ec);
      if (ec) {
        roll_back();
        fail("cannot replace", to, ec);
      }
    }
    fs::rename(stage_ / rel, to, ec);
    if (ec) {
      if (had_old) {
        std::error_code e2;
        fs::rename(backup / rel, to, e2);
      }
      roll_back();
      fail("cannot move the output into place:", to, ec);
    }
    moved.push_back({rel, had_old});
  }

  // The new set is in. What the previous set had and this one has not goes.
  const std::set<std::string> now(files.begin(), files.end());
  for (const auto& rel : read_manifest(target_)) {
    if (now.count(rel) != 0) continue;
    const fs::path p = target_ / rel;
    if (fs::is_regular_file(fs::symlink_status(p, ec))) {
      fs::remove(p, ec);
      remove_empty_parents(p.parent_path(), target_);
    }
  }
  std::string manifest = "# the files ehsctl wrote here last; the next command into this directory removes those it does not write\n";
  for (const auto& rel : files) manifest.append(rel).append("\n");
  try {
    write_file_atomically(target_ / kManifestName, manifest);
  } catch (const std::runtime_error&) {
    // The outputs are in place; without a manifest the next command only keeps extra files.
  }
  committed_ = true;
  files_ = files;
  fs::remove_all(stage_, ec);
  registry().erase({stage_, {}, {}});
}

std::vector<fs::path> abandon_uncommitted_outputs() {
  const std::lock_guard<std::mutex> lock(registry_mutex());
  g_abandoned = true;
  std::vector<fs::path> targets;
  for (const auto& [stage, target, created] : registry()) {
    std::error_code ec;
    // Workers may still be writing into it: a few passes.
    for (int pass = 0; pass < 5; ++pass) {
      fs::remove_all(stage, ec);
      if (!fs::exists(stage, ec)) break;
    }
    if (!created.empty()) remove_empty_parents(fs::absolute(target, ec).lexically_normal(), created.parent_path());
    targets.push_back(target);
  }
  return targets;
}

}  // namespace ehs::io

#include "ehs/io/gnuplot.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <fmt/core.h>

#include "ehs/io/atomic_file.hpp"

namespace ehs::io {

namespace fs = std::filesystem;

namespace {

// Runs `gnuplot script` in `dir` with stderr sent to `err_path`; returns the exit status
// (127: could not be started).
int spawn_gnuplot(const fs::path& dir, const std::string& script, const fs::path& err_path) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(fmt::format("cannot start gnuplot: {}", std::strerror(errno)));
  if (pid == 0) {
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err >= 0) {
      ::dup2(err, STDERR_FILENO);
      ::close(err);
    }
    const int devnull = ::open("/dev/null", O_RDWR);
    if (devnull >= 0) {
      ::dup2(devnull, STDIN_FILENO);
      ::dup2(devnull, STDOUT_FILENO);
      ::close(devnull);
    }
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(fmt::format("waiting for gnuplot: {}", std::strerror(errno)));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream ss(path);
  std::string entry;
  while (std::getline(ss, entry, ':')) {
    const fs::path candidate = fs::path(entry.empty() ? "." : entry) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string gnuplot_quote(const std::string& text) {
  std::string out(1, '\'');
  for (const char c : text) {
    if (c == '\'') out += '\'';
    out += c;
  }
  out += '\'';
  return out;
}

std::string pending_name(const std::string& figure) {
  std::string name(".");
  name.append(figure).append(".part");
  return name;
}

void run_gnuplot(const fs::path& dir, const std::string& script_name, const std::string& script,
                 const std::vector<std::string>& figures) {
  write_file_atomically(dir / script_name, script);
  const fs::path err_path = dir / ".gnuplot.stderr";
  const int status = spawn_gnuplot(dir, script_name, err_path);
  const std::string err = read_all(err_path);
  std::error_code ec;
  fs::remove(err_path, ec);
  auto discard = [&] {
    for (const auto& f : figures) fs::remove(dir / pending_name(f), ec);
  };
  if (status != 0) {
    discard();
    if (status == 127) {
      throw std::runtime_error("gnuplot could not be run: install gnuplot-nox (scripts/install-deps.sh does)");
    }
    throw std::runtime_error(fmt::format("gnuplot failed (exit status {}) on {}:\n{}", status,
                                         (dir / script_name).string(), err));
  }
  for (const auto& f : figures) {
    const fs::path pending = dir / pending_name(f);
    if (!fs::exists(pending)) {
      discard();
      throw std::runtime_error(fmt::format("gnuplot did not write {}:\n{}", (dir / f).string(), err));
    }
  }
  for (const auto& f : figures) fs::rename(dir / pending_name(f), dir / f);
}

}  // namespace ehs::io

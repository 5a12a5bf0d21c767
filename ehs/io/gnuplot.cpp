#include "ehs/io/gnuplot.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <cstdint>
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
    // gnuplot takes SIGINT and SIGTERM as usual, whatever the parent had blocked.
    sigset_t all;
    sigemptyset(&all);
    sigaddset(&all, SIGINT);
    sigaddset(&all, SIGTERM);
    ::sigprocmask(SIG_UNBLOCK, &all, nullptr);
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

std::string figure_problem(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec) return "it is missing";
  if (size == 0) return "it is empty";
  std::ifstream in(file, std::ios::binary);
  const auto ext = file.extension().string();
  if (ext == ".png" || (ext == ".part" && file.stem().extension() == ".png")) {
    // A PNG starts with its 8-byte signature and ends with the IEND chunk (length 0, the
    // type, and its fixed CRC AE 42 60 82): a file cut short by a full disk has no trailer.
    static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static constexpr unsigned char kTrailer[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    unsigned char head[8] = {};
    unsigned char tail[12] = {};
    in.read(reinterpret_cast<char*>(head), 8);
    if (size < 20 || std::memcmp(head, kSignature, 8) != 0) return "it is not a PNG file";
    in.seekg(static_cast<std::streamoff>(size - 12));
    in.read(reinterpret_cast<char*>(tail), 12);
    if (!in || std::memcmp(tail, kTrailer, 12) != 0) return "it is cut short (no IEND trailer: a full disk?)";
    return "";
  }
  if (ext == ".svg" || (ext == ".part" && file.stem().extension() == ".svg")) {
    const auto back = static_cast<std::streamoff>(std::min<std::uintmax_t>(size, 64));
    in.seekg(-back, std::ios::end);
    std::string tail(static_cast<std::size_t>(back), '\0');
    in.read(tail.data(), back);
    if (!in || tail.find("</svg>") == std::string::npos) return "it is cut short (no closing </svg>: a full disk?)";
    return "";
  }
  return "";
}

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
  // gnuplot exits 0 even when it could not write a figure (a full disk, ENOSPC): check what
  // it wrote, and what it said.
  for (const auto& f : figures) {
    const fs::path pending = dir / pending_name(f);
    if (const std::string problem = figure_problem(pending); !problem.empty()) {
      discard();
      throw std::runtime_error(fmt::format("gnuplot did not write {}: {}{}{}", (dir / f).string(), problem,
                                           err.empty() ? "" : "; gnuplot said:\n", err));
    }
  }
  if (err.find("rror") != std::string::npos || err.find("annot") != std::string::npos) {
    discard();
    throw std::runtime_error(fmt::format("gnuplot reported a problem on {}:\n{}", (dir / script_name).string(), err));
  }
  for (const auto& f : figures) {
    fs::rename(dir / pending_name(f), dir / f, ec);
    if (ec) {
      discard();
      throw std::runtime_error(fmt::format("cannot rename the figure onto {}: {}", (dir / f).string(), ec.message()));
    }
  }
}

}  // namespace ehs::io

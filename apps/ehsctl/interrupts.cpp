#include "interrupts.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <cstdio>
#include <string>
#include <thread>

#include "ehs/io/checkpoint.hpp"
#include "ehs/io/output_dir.hpp"

namespace ehsctl {

namespace {

std::atomic<const char*> g_command{"ehsctl"};
std::mutex g_hint_mutex;
std::string g_hint;

void wait_for_signal(sigset_t set) {
  int sig = 0;
  while (sigwait(&set, &sig) != 0) {
  }
  // A commit in progress finishes first; after this no commit happens.
  const auto targets = ehs::io::abandon_uncommitted_outputs();
  // A batch's checkpoint stays, to be resumed; its directory's lock goes with this process.
  ehs::io::abandon_batches();
  std::string where;
  for (const auto& t : targets) where.append(where.empty() ? "" : ", ").append(t.string());
  std::fprintf(stderr, "\nehsctl %s: interrupted by %s; %s\n", g_command.load(), sig == SIGINT ? "SIGINT" : "SIGTERM",
               where.empty() ? "nothing was being written"
                             : ("the unfinished outputs are removed, and " + where + " keeps what it had").c_str());
  {
    const std::lock_guard<std::mutex> lock(g_hint_mutex);
    if (!g_hint.empty()) std::fprintf(stderr, "%s\n", g_hint.c_str());
  }
  std::fflush(stderr);
  ::_exit(128 + sig);
}

}  // namespace

void handle_interrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread(wait_for_signal, set).detach();
}

void set_interrupted_command(const char* name) { g_command.store(name); }

void set_interrupt_hint(const std::string& hint) {
  const std::lock_guard<std::mutex> lock(g_hint_mutex);
  g_hint = hint;
}

}  // namespace ehsctl

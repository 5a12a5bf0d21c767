#pragma once
/// \file SIGINT and SIGTERM (Ctrl-C; what a batch system sends at its time limit): the
/// command's uncommitted outputs are removed, one line says so, and ehsctl exits with
/// 128 + the signal's number (130, 143). The signals are taken by a thread of their own
/// (sigwait), so the work in flight needs no polling and no handler runs inside it.

#include <string>

namespace ehsctl {

/// Blocks SIGINT and SIGTERM in the calling thread (and so in every thread it starts after)
/// and starts the thread that waits for them. Call first thing in main().
void handle_interrupts();

/// The subcommand being run, for the message ("run", "montecarlo", ...).
void set_interrupted_command(const char* name);

/// One more line for the message, e.g. how to resume the batch; "" for none.
void set_interrupt_hint(const std::string& hint);

}  // namespace ehsctl

#pragma once
// SIGTERM / SIGINT (what batch schedulers send before the wall-time limit, and Ctrl-C)
// only set a flag here: the handler does nothing else, which is all that is safe inside a
// signal handler. The Checkpointer polls the flag, the ranks agree on it with one
// allreduce, and all of them write a checkpoint at the same step and exit with
// kExitStopped. A second signal of the same kind gets the default action (SA_RESETHAND),
// so pressing Ctrl-C twice still kills a run that is stuck.
namespace rockdem {

// Install the handlers for SIGTERM and SIGINT (idempotent).
void install_stop_signal_handlers();
// The signal received since installation (or the last clear), 0 if none.
int stop_signal_received();
void clear_stop_signal();
// "SIGTERM", "SIGINT", ...
const char* signal_name(int sig);

}  // namespace rockdem

#include "cli/interrupt.hpp"

#include <csignal>

namespace cli {

namespace {
// A signal handler can reach nothing but a static object of this type: the one piece of
// process-wide state in the program, written only by the handler and the guard.
volatile std::sig_atomic_t caught_signal = 0;

void on_signal(int sig) {
  caught_signal = sig;
  std::signal(sig, SIG_DFL);  // a second Ctrl-C is not delayed by the checkpoint
}

using Handler = void (*)(int);
Handler previous_int = SIG_DFL, previous_term = SIG_DFL;
}  // namespace

InterruptGuard::InterruptGuard() {
  caught_signal = 0;
  previous_int = std::signal(SIGINT, on_signal);
  previous_term = std::signal(SIGTERM, on_signal);
}

InterruptGuard::~InterruptGuard() {
  std::signal(SIGINT, previous_int == SIG_ERR ? SIG_DFL : previous_int);
  std::signal(SIGTERM, previous_term == SIG_ERR ? SIG_DFL : previous_term);
}

int interrupt_signal() {
  return caught_signal;
}

}  // namespace cli

// Ctrl-C (SIGINT) and SIGTERM during a run: the handler only raises a flag, which is all a signal
// handler may safely do; the run looks at it between two steps, writes a checkpoint and stops
// with exit code 130. A second signal ends the process at once (the default action is put back
// by the first).
#pragma once

namespace cli {

// Catches SIGINT and SIGTERM for its lifetime (the previous handlers come back after).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

// The signal caught since the guard was made, or 0.
int interrupt_signal();

}  // namespace cli

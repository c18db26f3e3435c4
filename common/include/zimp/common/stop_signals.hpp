#pragma once
// SIGINT and SIGTERM taken synchronously: blocked in this thread and every thread started after
// it (so no handler runs, no I/O happens in one), and taken by wait() when the caller looks. A
// long-running verb (zimp record, the harness) stops cleanly on them: it flushes and closes
// what it writes. Children started through common/process.hpp get the signals back unblocked.

#include <signal.h>

namespace zimp {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();  // restores the mask it found
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The stop signal that arrived within `seconds` (0: only look), or 0.
  int wait(double seconds) const;

 private:
  sigset_t set_{};
  sigset_t old_{};
};

}  // namespace zimp

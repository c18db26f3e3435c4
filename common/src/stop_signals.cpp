#include "zimp/common/stop_signals.hpp"

#include <pthread.h>

#include <ctime>

namespace zimp {

StopSignals::StopSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set_, &old_);
}

StopSignals::~StopSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

int StopSignals::wait(double seconds) const {
  const auto whole = static_cast<time_t>(seconds);
  const timespec ts{whole, static_cast<long>((seconds - static_cast<double>(whole)) * 1e9)};
  const int sig = sigtimedwait(&set_, nullptr, &ts);
  return sig > 0 ? sig : 0;
}

}  // namespace zimp

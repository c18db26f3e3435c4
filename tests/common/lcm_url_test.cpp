// Private LCM ports: two reservations at once never share a port, and a port comes back when
// its holder ends (the flock dies with the file descriptor, or the process).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <optional>
#include <set>
#include <vector>

#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"

namespace zimp {
namespace {

bool port_is_held(int port) {
  const std::string path = std::string(getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp") + "/zimp-lcm-ports/" +
                           std::to_string(port) + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

TEST(LcmPortReservation, HeldPortsAreDistinctAndReleasedAtTheEnd) {
  std::vector<LcmPortReservation> held;
  std::set<int> ports;
  for (int i = 0; i < 50; ++i) {
    held.push_back(LcmPortReservation::reserve());
    ports.insert(held.back().port());
    EXPECT_EQ(held.back().url(), "udpm://239.255.76.67:" + std::to_string(held.back().port()) + "?ttl=0");
  }
  EXPECT_EQ(ports.size(), 50u);
  const int first = held.front().port();
  EXPECT_TRUE(port_is_held(first));
  held.clear();
  EXPECT_FALSE(port_is_held(first));
}

TEST(LcmPortReservation, AChildProcessDoesNotInheritTheLock) {
  // Sessions start the nodes as child processes; the lock must stay with the session alone, so
  // that a node left running never keeps a port from the next session.
  std::optional<LcmPortReservation> r = LcmPortReservation::reserve();
  const int port = r->port();
  Process child = Process::start({"sleep", {"/bin/sleep", "5"}, "", ""});  // exec'd when start returns
  r.reset();
  EXPECT_FALSE(port_is_held(port));  // O_CLOEXEC: the child does not hold it
  child.signal(SIGKILL);
  child.wait();
}

}  // namespace
}  // namespace zimp

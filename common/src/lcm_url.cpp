#include "zimp/common/lcm_url.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <random>
#include <stdexcept>
#include <utility>

namespace zimp {
namespace {

constexpr int kFirstPort = 20000;
constexpr int kPortCount = 40000;

std::string lock_folder() {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp && *tmp ? tmp : "/tmp") + "/zimp-lcm-ports";
}

}  // namespace

std::string lcm_url_for_port(int port) { return "udpm://" + std::string(kLcmMulticastGroup) + ":" + std::to_string(port) + "?ttl=0"; }

std::string default_lcm_url() {
  if (const char* env = std::getenv("LCM_DEFAULT_URL"); env != nullptr && *env != '\0') return env;
  return lcm_url_for_port(kLcmDefaultPort);
}

LcmPortReservation LcmPortReservation::reserve() {
  const std::string folder = lock_folder();
  if (::mkdir(folder.c_str(), 01777) == 0) ::chmod(folder.c_str(), 01777);  // shared by every user, like /tmp
  // A random start so that processes starting together rarely probe the same ports.
  std::random_device rd;
  const int start = static_cast<int>(rd() % kPortCount);
  for (int k = 0; k < kPortCount; ++k) {
    const int port = kFirstPort + (start + k) % kPortCount;
    const std::string path = folder + "/" + std::to_string(port) + ".lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return LcmPortReservation(fd, port);
    ::close(fd);
  }
  throw std::runtime_error(folder + ": no free LCM port in [20000, 60000)");
}

LcmPortReservation::LcmPortReservation(int fd, int port)
    : fd_(fd), port_(port), url_(lcm_url_for_port(port)) {}

LcmPortReservation::LcmPortReservation(LcmPortReservation&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), port_(other.port_), url_(std::move(other.url_)) {}

LcmPortReservation& LcmPortReservation::operator=(LcmPortReservation&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    port_ = other.port_;
    url_ = std::move(other.url_);
  }
  return *this;
}

LcmPortReservation::~LcmPortReservation() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace zimp

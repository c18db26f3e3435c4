#pragma once
// LCM URLs: the one default, and a multicast URL of this process's own. On Linux every socket bound to a UDP port receives
// the multicast traffic of every group joined on that port, so only the port separates two
// sessions (or tests) running at once on one machine. A port is held by an flock on
// $TMPDIR/zimp-lcm-ports/PORT.lock for the life of the reservation; the kernel drops the lock
// when the process dies, kill -9 included, so no port is ever lost.

#include <string>

namespace zimp {

inline constexpr const char* kLcmMulticastGroup = "239.255.76.67";
inline constexpr int kLcmDefaultPort = 7667;

// udpm://239.255.76.67:PORT?ttl=0 (ttl 0: the traffic never leaves this machine).
std::string lcm_url_for_port(int port);
// What every binary's --lcm-url defaults to: $LCM_DEFAULT_URL when set, else LCM's own default,
// lcm_url_for_port(7667) (the choice LCM makes for an empty URL).
std::string default_lcm_url();


class LcmPortReservation {
 public:
  // Throws std::runtime_error naming the lock folder when no port in [20000, 60000) is free.
  static LcmPortReservation reserve();

  LcmPortReservation(LcmPortReservation&& other) noexcept;
  LcmPortReservation& operator=(LcmPortReservation&& other) noexcept;
  LcmPortReservation(const LcmPortReservation&) = delete;
  LcmPortReservation& operator=(const LcmPortReservation&) = delete;
  ~LcmPortReservation();

  int port() const { return port_; }
  const std::string& url() const { return url_; }  // udpm://239.255.76.67:PORT?ttl=0

 private:
  LcmPortReservation(int fd, int port);
  int fd_ = -1;
  int port_ = 0;
  std::string url_;
};

}  // namespace zimp

#pragma once
// Datagrams the kernel dropped on this process's UDP sockets bound to a port (socket receive
// buffer full): the `drops` column of /proc/net/udp for the sockets in /proc/self/fd. These are
// losses before any message reaches the recorder, for every channel, zimp type or not.

#include <cstdint>
#include <optional>
#include <string>

namespace zimp::recorder {

// The port of a udpm:// URL, or nullopt for other providers.
std::optional<int> udpm_port(const std::string& url);

// Sum over this process's UDP sockets on `port`; nullopt when /proc cannot tell.
std::optional<std::uint64_t> socket_drops(int port);

}  // namespace zimp::recorder

#pragma once
// The standard LCM log format (what lcm-logger writes and lcm-logplayer and lcm::LogFile read).
// Each event, all integers big-endian:
//   uint32 sync 0xEDA1DA01 | int64 event number | int64 timestamp (us) | int32 channel length |
//   int32 data length | channel bytes (no terminator) | data bytes

#include <cstddef>
#include <cstdint>

namespace zimp::recorder {

inline constexpr std::uint32_t kSyncWord = 0xEDA1DA01u;
inline constexpr std::size_t kEventHeaderBytes = 4 + 8 + 8 + 4 + 4;
// Sanity limits that let the reader reject a damaged header instead of trusting it.
// LCM channel names are short; a zimp message (even a terrain octree) is well under 64 MiB.
inline constexpr std::uint32_t kMaxChannelBytes = 255;
inline constexpr std::uint32_t kMaxDataBytes = 64u << 20;

inline std::uint32_t load_be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}
inline std::uint64_t load_be64(const std::uint8_t* p) {
  return (std::uint64_t{load_be32(p)} << 32) | load_be32(p + 4);
}
inline void store_be32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}
inline void store_be64(std::uint8_t* p, std::uint64_t v) {
  store_be32(p, static_cast<std::uint32_t>(v >> 32));
  store_be32(p + 4, static_cast<std::uint32_t>(v));
}

}  // namespace zimp::recorder

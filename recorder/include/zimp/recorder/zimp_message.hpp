#pragma once
// Reading the common head of a zimp message without decoding it: every zimp type starts with
// its 8-byte LCM type hash, then int64 utime and int64 seq (big-endian). The hash is checked
// against the known types (lcmtypes/include/zimp/channels.hpp) before the fields are trusted.

#include <cstddef>
#include <cstdint>
#include <optional>

namespace zimp::recorder {

struct ZimpStamp {
  const char* type_name;  // "arm_state_t" (package zimp)
  std::int64_t utime;
  std::int64_t seq;
};

// The stamp of a zimp message, or nullopt for data that is not one of the published zimp types.
std::optional<ZimpStamp> zimp_stamp(const std::uint8_t* data, std::size_t size);

// True when the data is a zimp message that decodes to exactly `size` bytes (a full check,
// used when the log's structure alone cannot tell whether an event is intact).
bool decodes_exactly(const std::uint8_t* data, std::size_t size);

}  // namespace zimp::recorder

#include "zimp/recorder/zimp_message.hpp"

#include <new>
#include <stdexcept>

#include "zimp/channels.hpp"
#include "zimp/recorder/log_format.hpp"

namespace zimp::recorder {

std::optional<ZimpStamp> zimp_stamp(const std::uint8_t* data, std::size_t size) {
  if (size < 24) return std::nullopt;
  const auto hash = static_cast<std::int64_t>(load_be64(data));
  const auto utime = static_cast<std::int64_t>(load_be64(data + 8));
  const auto seq = static_cast<std::int64_t>(load_be64(data + 16));
#define ZIMP_STAMP_IF(channel, Type) \
  if (hash == Type::getHash()) return ZimpStamp{Type::getTypeName(), utime, seq};
  ZIMP_FOR_EACH_CHANNEL(ZIMP_STAMP_IF)
#undef ZIMP_STAMP_IF
  return std::nullopt;
}

bool decodes_exactly(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return false;
  const auto hash = static_cast<std::int64_t>(load_be64(data));
  const int n = static_cast<int>(size);
  // LCM's decode sizes a vector from the count it reads before checking the bytes are there, so
  // an overwritten count can ask for more memory than exists: that is "does not decode", too.
  try {
#define ZIMP_DECODE_IF(channel, Type)     \
  if (hash == Type::getHash()) {           \
    Type msg;                              \
    return msg.decode(data, 0, n) == n;    \
  }
    ZIMP_FOR_EACH_CHANNEL(ZIMP_DECODE_IF)
#undef ZIMP_DECODE_IF
  } catch (const std::bad_alloc&) {
    return false;
  } catch (const std::length_error&) {
    return false;
  }
  return false;
}

}  // namespace zimp::recorder

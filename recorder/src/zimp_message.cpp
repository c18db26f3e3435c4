#include "zimp/recorder/zimp_message.hpp"

#include "zimp/channels.hpp"
#include "zimp/lcm_schema.hpp"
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
  const auto stamp = zimp_stamp(data, size);
  if (!stamp) return false;
  // The schema walk stops at the first field past the data, so a damaged array count costs
  // nothing (LCM's generated decode would first resize a vector to it).
  const auto exact = zimp_schemas().encoded_size(stamp->type_name, data, size);
  return exact && *exact == size;
}

}  // namespace zimp::recorder

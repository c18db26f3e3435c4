#include "wire.hpp"

#include "zimp/channels.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::replay {
namespace {

template <typename T>
MessageHeader header_of(const T& m) {
  MessageHeader h;
  h.utime = m.utime;
  h.seq = m.seq;
  if constexpr (requires { m.inputs; }) h.inputs = m.inputs;
  if constexpr (requires { m.source; }) h.source = m.source;
  return h;
}

}  // namespace

std::optional<ChannelType> channel_type(std::string_view channel) {
#define ZIMP_REPLAY_TYPE(ch, T) \
  if (channel == (ch)) return ChannelType{T::getTypeName(), T::getHash()};
  ZIMP_FOR_EACH_CHANNEL(ZIMP_REPLAY_TYPE)
#undef ZIMP_REPLAY_TYPE
  return std::nullopt;
}

std::optional<std::int64_t> wire_hash(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return std::nullopt;
  std::uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | data[i];
  return static_cast<std::int64_t>(h);
}

std::optional<UtimeSeq> utime_seq(std::string_view channel, const std::uint8_t* data, std::size_t size) {
  const auto type = channel_type(channel);
  if (!type || wire_hash(data, size) != type->hash) return std::nullopt;
  const SchemaStruct* s = zimp_schemas().find(type->name);
  const bool leads = s != nullptr && s->members.size() >= 2 && s->members[0].name == "utime" && s->members[1].name == "seq" &&
                     s->members[0].kind == WireKind::kInt64 && s->members[1].kind == WireKind::kInt64 &&
                     s->members[0].dims.empty() && s->members[1].dims.empty();
  if (!leads) {
    const auto h = decode_header(channel, data, size);
    if (!h) return std::nullopt;
    return UtimeSeq{h->utime, h->seq};
  }
  const auto exact = SchemaSet::encoded_size(*s, data, size);
  if (!exact || *exact != size) return std::nullopt;
  return UtimeSeq{*wire_hash(data + 8, size - 8), *wire_hash(data + 16, size - 16)};  // big-endian int64s
}

std::optional<MessageHeader> decode_header(std::string_view channel, const std::uint8_t* data, std::size_t size) {
#define ZIMP_REPLAY_HEADER(ch, T)                  \
  if (channel == (ch)) {                           \
    T m;                                           \
    if (!safe_decode(data, size, m)) return std::nullopt; \
    return header_of(m);                           \
  }
  ZIMP_FOR_EACH_CHANNEL(ZIMP_REPLAY_HEADER)
#undef ZIMP_REPLAY_HEADER
  return std::nullopt;
}

}  // namespace zimp::replay

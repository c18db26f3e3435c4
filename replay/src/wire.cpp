#include "wire.hpp"

#include <array>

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

namespace {

std::int64_t load_int64(const std::uint8_t* p) { return *wire_hash(p, 8); }  // big-endian
std::uint32_t load_uint32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

bool is_scalar(const SchemaMember& m, WireKind kind) { return m.kind == kind && m.dims.empty(); }

// Where a type's header fields are among its members (-1: it has none), when they have the
// shapes the reader below assumes: int64 utime and seq, a string source, inputs an array of
// input_ref_t {string channel; int64 seq; int64 utime} sized by an int32 member.
struct HeaderLayout {
  int utime = -1, seq = -1, source = -1, inputs = -1, inputs_count = -1;
};
std::optional<HeaderLayout> header_layout(const SchemaStruct& s) {
  HeaderLayout l;
  for (std::size_t i = 0; i < s.members.size(); ++i) {
    const SchemaMember& m = s.members[i];
    const int at = static_cast<int>(i);
    if (m.name == "utime") {
      if (!is_scalar(m, WireKind::kInt64)) return std::nullopt;
      l.utime = at;
    } else if (m.name == "seq") {
      if (!is_scalar(m, WireKind::kInt64)) return std::nullopt;
      l.seq = at;
    } else if (m.name == "source" && m.kind == WireKind::kString) {
      if (!m.dims.empty()) return std::nullopt;
      l.source = at;
    } else if (m.name == "inputs") {
      const SchemaStruct* r = m.nested;
      const bool ref_shape = m.kind == WireKind::kStruct && r != nullptr && r->members.size() == 3 &&
                             r->members[0].name == "channel" && is_scalar(r->members[0], WireKind::kString) &&
                             r->members[1].name == "seq" && is_scalar(r->members[1], WireKind::kInt64) &&
                             r->members[2].name == "utime" && is_scalar(r->members[2], WireKind::kInt64);
      if (!ref_shape || m.sizes.size() != 1 || m.sizes[0].member < 0 ||
          !is_scalar(s.members[static_cast<std::size_t>(m.sizes[0].member)], WireKind::kInt32)) {
        return std::nullopt;
      }
      l.inputs = at;
      l.inputs_count = m.sizes[0].member;
    }
  }
  if (l.utime < 0 || l.seq < 0) return std::nullopt;
  return l;
}

// The fields a message's header holds, read off the wire once the schema walk has proved the
// bytes are one intact message (every offset, count and length below is then in range).
// `with_names`: also its inputs and source (a copy each), else utime and seq only.
MessageHeader read_header(const HeaderLayout& l, const std::uint8_t* data, const std::size_t* offsets, bool with_names) {
  MessageHeader h;
  h.utime = load_int64(data + offsets[l.utime]);
  h.seq = load_int64(data + offsets[l.seq]);
  if (!with_names) return h;
  if (l.source >= 0) {
    const std::uint8_t* p = data + offsets[l.source];
    h.source.assign(reinterpret_cast<const char*>(p + 4), load_uint32(p) - 1);  // the length counts the NUL
  }
  if (l.inputs >= 0) {
    const auto count = static_cast<std::int32_t>(load_uint32(data + offsets[l.inputs_count]));
    const std::uint8_t* p = data + offsets[l.inputs];
    h.inputs.resize(static_cast<std::size_t>(count));
    for (input_ref_t& r : h.inputs) {
      const std::uint32_t len = load_uint32(p);
      r.channel.assign(reinterpret_cast<const char*>(p + 4), len - 1);
      p += 4 + len;
      r.seq = load_int64(p);
      r.utime = load_int64(p + 8);
      p += 16;
    }
  }
  return h;
}

// Every member's offset fits here (our largest type has fewer than 30 members); a larger type
// goes through the generated decode.
constexpr std::size_t kMaxHeaderMembers = 64;

std::optional<MessageHeader> decode_generated(std::string_view channel, const std::uint8_t* data, std::size_t size) {
#define ZIMP_REPLAY_HEADER(ch, T)                         \
  if (channel == (ch)) {                                  \
    T m;                                                  \
    if (!safe_decode(data, size, m)) return std::nullopt; \
    return header_of(m);                                  \
  }
  ZIMP_FOR_EACH_CHANNEL(ZIMP_REPLAY_HEADER)
#undef ZIMP_REPLAY_HEADER
  return std::nullopt;
}

// Off the wire through the schema: decoding a whole plan or command to read its header was most
// of the replay feed's time (replay/README.md "Replay speed"). The generated decode stays for a
// type whose header has another shape.
std::optional<MessageHeader> header(std::string_view channel, const std::uint8_t* data, std::size_t size, bool with_names) {
  const auto type = channel_type(channel);
  if (!type) return std::nullopt;
  const SchemaStruct* s = zimp_schemas().find(type->name);
  const auto layout = s != nullptr && s->members.size() <= kMaxHeaderMembers ? header_layout(*s) : std::nullopt;
  if (!layout) return decode_generated(channel, data, size);
  if (wire_hash(data, size) != type->hash) return std::nullopt;
  std::array<std::size_t, kMaxHeaderMembers> offsets{};
  const auto exact = SchemaSet::member_offsets(*s, data, size, offsets);
  if (!exact || *exact != size) return std::nullopt;
  return read_header(*layout, data, offsets.data(), with_names);
}

}  // namespace

std::optional<UtimeSeq> utime_seq(std::string_view channel, const std::uint8_t* data, std::size_t size) {
  const auto h = header(channel, data, size, false);
  if (!h) return std::nullopt;
  return UtimeSeq{h->utime, h->seq};
}

std::optional<MessageHeader> decode_header(std::string_view channel, const std::uint8_t* data, std::size_t size) {
  return header(channel, data, size, true);
}

}  // namespace zimp::replay

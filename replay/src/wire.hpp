#pragma once
// What replay needs of any zimp message without knowing its node: the type a channel carries and
// its hash, and each message's utime, seq, inputs and source (the X-macro of channels.hpp).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zimp/input_ref_t.hpp"

namespace zimp::replay {

struct ChannelType {
  std::string name;  // "aliengo_state_t"
  std::int64_t hash = 0;
};
std::optional<ChannelType> channel_type(std::string_view channel);

// The hash an encoded message starts with (big-endian), nullopt when it is shorter than 8 bytes.
std::optional<std::int64_t> wire_hash(const std::uint8_t* data, std::size_t size);

struct MessageHeader {
  std::int64_t utime = 0, seq = 0;
  std::vector<input_ref_t> inputs;  // empty for types without
  std::string source;               // event_t's; empty for the others
};
// utime and seq of an intact message of the channel's type, without decoding the rest (every
// zimp channel type starts with them; checked against the schema); nullopt otherwise.
struct UtimeSeq {
  std::int64_t utime = 0, seq = 0;
};
std::optional<UtimeSeq> utime_seq(std::string_view channel, const std::uint8_t* data, std::size_t size);

// nullopt when the bytes are not one intact message of the channel's type.
std::optional<MessageHeader> decode_header(std::string_view channel, const std::uint8_t* data, std::size_t size);

}  // namespace zimp::replay

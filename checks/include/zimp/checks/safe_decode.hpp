#pragma once
// Decoding logged messages without trusting their array lengths. LCM's generated decode resizes
// a vector to the count it reads before checking that the bytes are there, so an overwritten
// count (damage the framing cannot see) would allocate gigabytes. Each count is checked against
// the bytes left first; a message that fails any check is reported as undecodable.

#include <cstddef>
#include <cstdint>

#include "zimp/channels.hpp"

namespace zimp::checks {

// True when `data` holds exactly one T and every array count in it fits in `size` bytes.
template <typename T>
bool safe_decode(const void* data, std::size_t size, T& out);

}  // namespace zimp::checks

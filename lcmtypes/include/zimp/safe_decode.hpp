#pragma once
// Decoding a zimp message from untrusted bytes (a log, a UDP packet) without trusting its array
// counts: the schema walk (lcm_schema.hpp) proves every count and string fits in the bytes
// first, so LCM's generated decode never resizes a vector to a damaged count.

#include <climits>
#include <cstddef>
#include <cstdint>

#include "zimp/lcm_schema.hpp"

namespace zimp {

// True when `data` holds exactly one T (hash included) and `out` was decoded from it.
template <typename T>
bool safe_decode(const void* data, std::size_t size, T& out) {
  if (size > static_cast<std::size_t>(INT_MAX)) return false;
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  static const SchemaStruct& schema = *zimp_schemas().find(T::getTypeName());  // immutable; looked up once
  const auto exact = SchemaSet::encoded_size(schema, bytes, size);
  if (!exact || *exact != size) return false;
  return out.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}

}  // namespace zimp

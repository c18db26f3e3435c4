#pragma once
// The zimp wire schema read from the .lcm texts themselves (embedded at build time), for two
// jobs the generated code cannot do:
//  - `encoded_size`: walk a message's bytes field by field and say whether every array count
//    and string length fits in the bytes there are, without allocating. LCM's generated decode
//    resizes a vector to the count it reads before checking the bytes, so one overwritten count
//    (damage a log's framing cannot see, or a bad packet on the network) allocates gigabytes,
//    throws, or under ASan aborts. `safe_decode` (safe_decode.hpp) walks first, then decodes.
//  - `decode_values`: every field as a column name ("q[3]" for array elements,
//    "inputs[0].channel" for nested structs) and its value, for `zimp replay`'s field-by-field
//    comparison; `decode` the same as text, for `zimp log export --csv`. A new type or field is
//    exported and compared as soon as its .lcm file changes.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace zimp {

enum class WireKind : std::uint8_t { kInt8, kByte, kBoolean, kInt16, kInt32, kInt64, kFloat, kDouble, kString, kStruct };

struct SchemaStruct;

struct SchemaMember {
  std::string type;               // primitive name or struct name (without package)
  std::string name;
  std::vector<std::string> dims;  // as written: each a number or the name of an earlier member

  // Resolved once the whole schema is read.
  struct Size {
    std::int64_t fixed = 0;
    int member = -1;  // >= 0: the size is the value of that earlier member of the same struct
  };
  WireKind kind = WireKind::kStruct;
  const SchemaStruct* nested = nullptr;  // kind == kStruct
  std::vector<Size> sizes;               // one per dimension
  std::size_t fixed_bytes = 0;           // > 0: a number or fixed-size array, always this many bytes
};

struct SchemaStruct {
  std::string name;
  std::vector<SchemaMember> members;
  std::size_t min_encoded_size = 0;  // with every variable count zero and every string empty
};

// One field of a decoded message: integers and booleans exactly, floats (widened) and doubles
// bit for bit, strings and byte arrays (a blob such as an octree: one hex text) as text.
struct FieldValue {
  enum class Form : std::uint8_t { kInteger, kReal, kText };
  std::string column;
  Form form = Form::kReal;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string text;

  // The number (an integer as a double), or nullopt for text.
  std::optional<double> number() const;
  // As `decode` writes it: reals with 17 significant digits, integers in decimal.
  std::string to_text() const;
  // The same value, bit for bit (a NaN equals a NaN with the same bits).
  bool same_value(const FieldValue& o) const;
};

class SchemaSet {
 public:
  // Parses every .lcm text; throws std::runtime_error "FILE: line N: ..." on text it cannot read
  // and "TYPE.MEMBER: ..." for an unknown type or an array size that names no earlier integer.
  explicit SchemaSet(const std::vector<std::pair<std::string, std::string>>& files);
  SchemaSet(const SchemaSet&) = delete;  // members point into structs_
  SchemaSet& operator=(const SchemaSet&) = delete;

  const SchemaStruct* find(std::string_view name) const;

  // The exact encoded size of the message of struct `name` at the start of `data` (8-byte hash
  // first; the hash value itself is left to the generated decode), or nullopt when a field runs
  // past `size`, a count is negative, or a string has no room for its NUL. Never allocates.
  std::optional<std::size_t> encoded_size(std::string_view name, const std::uint8_t* data, std::size_t size) const;
  static std::optional<std::size_t> encoded_size(const SchemaStruct& s, const std::uint8_t* data, std::size_t size);
  // The same walk, also writing where each of the struct's members starts (offsets[i] for
  // s.members[i], from the start of `data`): a reader that wants a few fields of a large
  // message takes them from there instead of decoding it all. nullopt as encoded_size, or when
  // `offsets` is shorter than the struct's members.
  static std::optional<std::size_t> member_offsets(const SchemaStruct& s, const std::uint8_t* data, std::size_t size,
                                                   std::span<std::size_t> offsets);

  // Decodes a message of struct `name` into its fields in field order. Throws
  // std::runtime_error unless the data is exactly one such message.
  std::vector<FieldValue> decode_values(std::string_view name, const std::uint8_t* data, std::size_t size) const;
  // The same into `out`, whose elements (and their strings' capacity) are reused: comparing
  // thousands of messages allocates once.
  void decode_values(std::string_view name, const std::uint8_t* data, std::size_t size, std::vector<FieldValue>& out) const;
  // The same as (column, text) pairs (FieldValue::to_text).
  std::vector<std::pair<std::string, std::string>> decode(std::string_view name, const std::uint8_t* data,
                                                          std::size_t size) const;

 private:
  void resolve();  // member kinds, nested pointers, array sizes, minimum sizes
  std::map<std::string, SchemaStruct, std::less<>> structs_;
};

// The zimp schema compiled into this binary (lcmtypes/*.lcm). Immutable.
const SchemaSet& zimp_schemas();

}  // namespace zimp

#pragma once
// Decoding any zimp message field by field from the .lcm schema text (embedded at build time),
// for `zimp log export --csv`: one column per scalar, "q[3]" for array elements and
// "inputs[0].channel" for nested structs. No per-type code, so a new type or field is exported
// as soon as its .lcm file changes.

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace zimp::recorder {

struct SchemaMember {
  std::string type;               // primitive name or struct name (without package)
  std::string name;
  std::vector<std::string> dims;  // each a number or the name of an earlier member
};

struct SchemaStruct {
  std::string name;
  std::vector<SchemaMember> members;
};

class SchemaSet {
 public:
  // Parses every .lcm text; throws std::runtime_error "FILE: line N: ..." on text it cannot read.
  explicit SchemaSet(const std::vector<std::pair<std::string, std::string>>& files);
  const SchemaStruct* find(const std::string& name) const;

  // Decodes a message of struct `name` (data starts with its 8-byte hash) into (column, value)
  // pairs in field order. Throws std::runtime_error when the data is shorter than the schema says.
  std::vector<std::pair<std::string, std::string>> decode(const std::string& name, const std::uint8_t* data,
                                                          std::size_t size) const;

 private:
  std::map<std::string, SchemaStruct> structs_;
};

// The zimp schema compiled into this binary (lcmtypes/*.lcm).
const SchemaSet& zimp_schemas();

}  // namespace zimp::recorder

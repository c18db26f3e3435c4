#pragma once
// The LCM hash of every zimp type, as "zimp.<type> 0x<hash>" lines in name order.

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "zimp/build_id_t.hpp"
#include "zimp/channels.hpp"
#include "zimp/config_file_t.hpp"
#include "zimp/input_ref_t.hpp"

namespace zimp::test {

inline std::string fingerprint_list() {
  std::map<std::string, uint64_t> hashes;
#define ZIMP_ADD_HASH(channel, type) hashes[std::string("zimp.") + type::getTypeName()] = static_cast<uint64_t>(type::getHash());
  ZIMP_FOR_EACH_CHANNEL(ZIMP_ADD_HASH)
  ZIMP_ADD_HASH(, ::zimp::input_ref_t)
  ZIMP_ADD_HASH(, ::zimp::config_file_t)
  ZIMP_ADD_HASH(, ::zimp::build_id_t)
#undef ZIMP_ADD_HASH
  std::string out;
  for (const auto& [name, hash] : hashes) {
    char line[128];
    std::snprintf(line, sizeof line, "%s 0x%016llx\n", name.c_str(), static_cast<unsigned long long>(hash));
    out += line;
  }
  return out;
}

}  // namespace zimp::test

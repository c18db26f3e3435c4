#pragma once
// The wall clock as UTC text, for records' metadata only (never an input of a step).
#include <ctime>
#include <string>

namespace zimp::deploy {

// strftime of now in UTC: "%Y-%m-%dT%H:%M:%SZ" for a record, "%Y%m%dT%H%M%SZ" for a folder name.
inline std::string utc_now(const char* format) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}

}  // namespace zimp::deploy

#pragma once
// A private scratch folder under $TMPDIR, removed when it goes out of scope (kept when
// ZIMP_REPLAY_KEEP is set, for a look at a feed or a resimulated session).

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace zimp::replay {

struct WorkDir {
  std::filesystem::path path;
  explicit WorkDir(const char* what = "replay") {
    static std::atomic<int> counter{0};
    path = std::filesystem::temp_directory_path() /
           ("zimp-" + std::string(what) + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  WorkDir(const WorkDir&) = delete;
  WorkDir& operator=(const WorkDir&) = delete;
  ~WorkDir() {
    if (std::getenv("ZIMP_REPLAY_KEEP") != nullptr) return;
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string operator/(const char* name) const { return (path / name).string(); }
};

}  // namespace zimp::replay

#pragma once
// Runs a command line and captures its exit code, stdout and stderr (for CLI tests).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "zimp/common/process.hpp"

namespace zimp::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline CommandResult run_command(const std::string& command) {
  const std::string dir = std::filesystem::temp_directory_path() / ("zimp_cmd_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // Through the one process runner (common/process.hpp): the shell dies with the test.
  Process sh = Process::start({"command", {"/bin/sh", "-c", command}, dir + "/out", dir + "/err"});
  CommandResult r;
  r.exit_code = sh.wait().shell_code();
  r.out = slurp(dir + "/out");
  r.err = slurp(dir + "/err");
  std::filesystem::remove_all(dir);
  return r;
}

// A fresh directory for the test's files, in the build tree (not the system temp dir, where every
// run's session logs piled up: they go with the build tree), named for the test and the process.
inline std::string scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(ZIMP_BINARY_DIR) / "test_scratch" / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace zimp::test

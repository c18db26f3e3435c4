#pragma once
// Background processes for the recorder tests, through common's process runner: start with
// output to files, signal, wait.
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "zimp/common/process.hpp"

namespace zimp::test {

inline Process spawn(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path) {
  return Process::start({argv[0], argv, out_path, err_path});
}

// Exit code, or 128 + signal.
inline int wait_exit(Process& p) { return p.wait().shell_code(); }

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

}  // namespace zimp::test

#include "zimp/common/node_ready.hpp"

#include <fstream>
#include <iostream>

namespace zimp {

void announce_ready() { std::cout << kNodeReadyLine << std::endl; }

bool output_says_ready(const std::string& stdout_path) {
  std::ifstream in(stdout_path);
  std::string line;
  while (std::getline(in, line)) {
    if (line == kNodeReadyLine) return true;
  }
  return false;
}

}  // namespace zimp

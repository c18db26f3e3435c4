// lcmtypes_fingerprints [--write FILE]: prints (or writes) the committed fingerprint list.
#include <cstring>
#include <fstream>
#include <iostream>

#include "fingerprints.hpp"

int main(int argc, char** argv) {
  const std::string list = zimp::test::fingerprint_list();
  if (argc == 3 && std::strcmp(argv[1], "--write") == 0) {
    std::ofstream(argv[2]) << list;
    return 0;
  }
  if (argc != 1) {
    std::cerr << "usage: lcmtypes_fingerprints [--write FILE]\n";
    return 2;
  }
  std::cout << list;
  return 0;
}

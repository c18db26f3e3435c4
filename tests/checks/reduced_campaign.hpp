#pragma once
// A shipped campaign file (datasets/campaigns/NAME.yaml) reduced for a test: each `from` replaced
// by its `to` (each must be there once), its ../configs/ paths made absolute, run through
// `zimp campaign --jobs 2 --json`; the tests of the READMEs' campaign figures use it.

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "../cli/run_command.hpp"

namespace zimp::test {

inline CommandResult run_reduced_campaign(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::string source = ZIMP_SOURCE_DIR;
  std::string text = slurp(source + "/datasets/campaigns/" + name + ".yaml");
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << name << ".yaml no longer has: " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  for (std::size_t at; (at = text.find("../configs/")) != std::string::npos;) text.replace(at, 11, source + "/datasets/configs/");
  const std::string dir = scratch_dir(name);
  write_file(dir + "/" + name + ".yaml", text);
  return run_command(std::string(ZIMP_BINARY) + " campaign " + dir + "/" + name + ".yaml --jobs 2 --out " + dir + "/out --json");
}

}  // namespace zimp::test

// The schema only changes on purpose: type hashes must match the committed list.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "fingerprints.hpp"

TEST(LcmFingerprints, MatchCommittedList) {
  std::ifstream in(std::string(ZIMP_SOURCE_DIR) + "/lcmtypes/fingerprints.txt");
  ASSERT_TRUE(in) << "lcmtypes/fingerprints.txt is missing";
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(zimp::test::fingerprint_list(), committed.str())
      << "A .lcm type changed. If deliberate, regenerate with\n"
         "  build/release/tests/lcmtypes_fingerprints --write lcmtypes/fingerprints.txt";
}

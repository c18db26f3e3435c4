// `zimp analyze` as a user runs it: hand-computed answers, JSON contracts, exit code 2 with one
// line naming the file and field for every kind of bad input, never a crash.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace zimp {
namespace {

using test::run_command;

const std::string kZimp = ZIMP_BINARY;

nlohmann::json zmp_json(const std::string& state) {
  const std::string dir = test::scratch_dir("zmp");
  test::write_file(dir + "/state.json", state);
  const auto r = run_command(kZimp + " analyze zmp --json --state " + dir + "/state.json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

const char* kFeet = R"("feet": [[0.24,-0.15,0],[0.24,0.15,0],[-0.24,-0.15,0],[-0.24,0.15,0]])";

TEST(CliAnalyzeZmp, StaticQuadrilateral) {
  const auto j = zmp_json(std::string(R"({"mass": 25, "com": [0.05, 0.01, 0.35], "com_acc": [0,0,0], )") + kFeet +
                          R"(, "contact": [1,1,1,1]})");
  EXPECT_NEAR(j["zmp"][0].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(j["zmp"][1].get<double>(), 0.01, 1e-9);
  EXPECT_NEAR(j["margin"].get<double>(), 0.14, 1e-9);
}

TEST(CliAnalyzeZmp, AcceleratingTriangle) {
  // RL swings; ZMP x = 0.05 - 0.35 * 0.5 / 9.81; the triangle FR, FL, RR.
  const auto j = zmp_json(std::string(R"({"mass": 25, "com": [0.05, 0.0, 0.35], "com_acc": [0.5,0,0], )") + kFeet +
                          R"(, "contact": [1,1,1,0]})");
  const double x = 0.05 - 0.35 * 0.5 / 9.81;
  EXPECT_NEAR(j["zmp"][0].get<double>(), x, 1e-9);
  // Nearest edge: the diagonal FL (0.24,0.15) - RR (-0.24,-0.15): distance of (x, 0) to it.
  const double d = std::abs(x * 0.30 - 0.0 * 0.48) / std::hypot(0.48, 0.30);
  EXPECT_NEAR(j["margin"].get<double>(), d, 1e-9);
}

TEST(CliAnalyzeZmp, PushedTwoFootAndOneFoot) {
  // 20 N forward at 0.5 m height on 25 kg: x = 5 * 0.5 ... = 0.02 + 0.5*20/(25*9.81)
  const std::string push = R"("f_ext": [20, 0, 0], "p_ext": [0.6, 0, 0.5], )";
  const auto two = zmp_json(std::string(R"({"mass": 25, "com": [0.02, 0.0, 0.35], "com_acc": [0,0,0], )") + push + kFeet +
                            R"(, "contact": [1,0,0,1]})");
  const double x = 0.02 + 0.5 * 20 / (25 * 9.81);
  EXPECT_NEAR(two["zmp"][0].get<double>(), x, 1e-9);
  EXPECT_NEAR(two["margin"].get<double>(), -std::abs(x * 0.30) / std::hypot(0.48, 0.30), 1e-9);
  const auto one = zmp_json(std::string(R"({"mass": 25, "com": [0.02, 0.0, 0.35], "com_acc": [0,0,0], )") + push + kFeet +
                            R"(, "contact": [0,0,1,0]})");
  EXPECT_NEAR(one["margin"].get<double>(), -std::hypot(x + 0.24, 0.15), 1e-9);
}

struct BadInput {
  std::string name;
  std::string state;
  std::string field;  // must appear in the one-line error
};

TEST(CliAnalyzeZmp, BadInputExitsTwoNamingTheField) {
  const std::string ok_tail = std::string(kFeet) + R"(, "contact": [1,1,1,1]})";
  const std::vector<BadInput> cases = {
      {"malformed", R"({"mass": 25, "com": [0,0)", "malformed JSON"},
      {"missing_mass", std::string(R"({"com": [0,0,0.3], "com_acc": [0,0,0], )") + ok_tail, "mass: missing"},
      {"negative_mass", std::string(R"({"mass": -3, "com": [0,0,0.3], "com_acc": [0,0,0], )") + ok_tail, "mass: must be > 0"},
      {"short_com", std::string(R"({"mass": 3, "com": [0,0], "com_acc": [0,0,0], )") + ok_tail, "com: expected 3 numbers"},
      {"text_acc", std::string(R"({"mass": 3, "com": [0,0,0.3], "com_acc": [0,"x",0], )") + ok_tail, "com_acc[1]: expected a number"},
      {"huge", std::string(R"({"mass": 1e999, "com": [0,0,0.3], "com_acc": [0,0,0], )") + ok_tail, "number overflow parsing '1e999'"},
      {"three_feet", R"({"mass": 3, "com": [0,0,0.3], "com_acc": [0,0,0], "feet": [[0,0,0],[0,0,0],[0,0,0]], "contact": [1,1,1,1]})", "feet: expected 4 points"},
      {"bad_flag", std::string(R"({"mass": 3, "com": [0,0,0.3], "com_acc": [0,0,0], )") + kFeet + R"(, "contact": [1,2,1,1]})", "contact[1]"},
      {"no_contact", std::string(R"({"mass": 3, "com": [0,0,0.3], "com_acc": [0,0,0], )") + kFeet + R"(, "contact": [0,0,0,0]})", "contact: no foot"},
      {"force_no_point", std::string(R"({"mass": 3, "com": [0,0,0.3], "com_acc": [0,0,0], "f_ext": [1,0,0], )") + ok_tail, "p_ext: missing"},
  };
  const std::string dir = test::scratch_dir("zmp_bad");
  for (const BadInput& c : cases) {
    const std::string path = dir + "/" + c.name + ".json";
    test::write_file(path, c.state);
    const auto r = run_command(kZimp + " analyze zmp --json --state " + path);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.field), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
  const auto missing = run_command(kZimp + " analyze zmp --state " + dir + "/nope.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.json: cannot read"), std::string::npos) << missing.err;
}

TEST(CliAnalyzeBode, StockArmFig5b) {
  for (const std::string regime : {"ud", "cd", "od"}) {
    const auto r = run_command(kZimp + " analyze bode --json --payload 2.5 --regime " + regime);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["frequency_hz"].size(), j["magnitude"].size());
    EXPECT_NEAR(j["frequency_hz"].front().get<double>(), 0.1, 1e-12);
    EXPECT_NEAR(j["frequency_hz"].back().get<double>(), 100.0, 1e-9);
    if (regime == "ud") {
      ASSERT_TRUE(j["peak_hz"].is_number()) << r.out.substr(0, 200);
      EXPECT_GT(j["peak_hz"].get<double>(), 0.8);
      EXPECT_LT(j["peak_hz"].get<double>(), 1.3);
    } else {
      EXPECT_TRUE(j["peak_hz"].is_null()) << regime;
    }
  }
}

TEST(CliAnalyzeBode, ExplicitValuesAndFigure) {
  const std::string dir = test::scratch_dir("bode");
  const auto r = run_command(kZimp + " analyze bode --json --k 140 --c 1.5 --payload 2.5 --z-load 0.35 --total-mass 29 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["peak_hz"].get<double>(), std::sqrt(140 / 2.5) / (2 * M_PI), 0.03);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/bode.png") > 1000);
  EXPECT_TRUE(std::filesystem::exists(dir + "/bode.csv"));
}

TEST(CliAnalyze, BadArgumentsExitTwoWithOneLine) {
  const std::string dir = test::scratch_dir("arm_bad");
  test::write_file(dir + "/neg.yaml", "arm:\n  mount: [0.25, 0, 0.06]\n  link1_length: -0.3\n");
  test::write_file(dir + "/broken.yaml", "arm: {mount: [0.25, 0\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"analyze bode --payload -1 --regime cd", "--payload"},
      {"analyze bode --payload 2.5 --regime xd", "--regime"},
      {"analyze bode --k 100 --payload 2", "--c: missing"},
      {"analyze bode --k nan --c 1 --payload 2 --z-load 0.3 --total-mass 30", "--k"},
      {"analyze modes --payload 2.5 --arm " + dir + "/neg.yaml", "arm.link1_length: must be > 0"},
      {"analyze modes --payload 2.5 --arm " + dir + "/broken.yaml", "broken.yaml: (yaml)"},
      {"analyze modes --payload 99", "no spring set"},
      {"analyze advise --payload 2.5", "--step-frequency: missing"},
      {"analyze advise --payload 2.5 --step-frequency 0", "--step-frequency"},
      {"analyze nosuchverb", "nosuchverb"},
  };
  for (const auto& [args, needle] : cases) {
    const auto r = run_command(kZimp + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

TEST(CliAnalyzeModes, JsonContractAndRegime) {
  const auto r = run_command(kZimp + " analyze modes --json --payload 2.5 --regime cd");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["regime"], "cd");
  ASSERT_EQ(j["modes"].size(), 3u);
  for (const auto& m : j["modes"]) {
    EXPECT_GT(m["frequency_hz"].get<double>(), 0.0);
    EXPECT_GT(m["damping_ratio"].get<double>(), 0.0);
    EXPECT_TRUE(m["direction"].is_string());
  }
}

TEST(CliAnalyzeAdvise, CriticalDampingMakesCd) {
  const auto r = run_command(kZimp + " analyze advise --json --payload 2.5 --step-frequency 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double c = j["critical_joint_damping"].get<double>();
  EXPECT_GT(c, 0.5);
  EXPECT_LT(c, 20.0);
  EXPECT_EQ(j["modes"].size(), 3u);
}

TEST(Cli, HelpOnEveryVerb) {
  for (const std::string args : {"--help", "analyze --help", "analyze zmp --help", "analyze bode --help", "analyze modes --help",
                                 "analyze advise --help"}) {
    const auto r = run_command(kZimp + " " + args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args;
  }
}

}  // namespace
}  // namespace zimp

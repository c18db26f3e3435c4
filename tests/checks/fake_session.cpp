// A stand-in for `zimp session` in campaign tests: reads the scenario's payload and regime and
// writes a short log whose ZMP margin is known from them:
//   margin(k) = 0.10 - 0.01 payload + A sin(2 pi k / 40),  A = 0.06 for ud, 0.02 for od, 0 for cd.
//   fake_session --scenario FILE --out DIR [--json]
// FAKE_SESSION_FAIL_PAYLOAD=P makes it fail (exit 3, no log) for that payload;
// FAKE_SESSION_COUNTER=FILE appends one line per invocation; FAKE_SESSION_SLEEP=S waits S seconds
// after that, before it writes anything (a session still running when its campaign is killed).
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#include "session_builder.hpp"

int main(int argc, char** argv) {
  std::string scenario, out;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--scenario") scenario = argv[i + 1];
    if (std::string(argv[i]) == "--out") out = argv[i + 1];
  }
  if (const char* counter = std::getenv("FAKE_SESSION_COUNTER")) std::ofstream(counter, std::ios::app) << scenario << "\n";
  if (const char* sleep_s = std::getenv("FAKE_SESSION_SLEEP")) std::this_thread::sleep_for(std::chrono::duration<double>(std::stod(sleep_s)));
  const YAML::Node s = YAML::LoadFile(scenario)["scenario"];
  const double payload = s["payload"].as<double>();
  const std::string regime = s["regime"].as<std::string>();
  if (const char* fail = std::getenv("FAKE_SESSION_FAIL_PAYLOAD"); fail && std::stod(fail) == payload) {
    std::cerr << "fake_session: asked to fail\n";
    return 3;
  }
  const double amplitude = regime == "ud" ? 0.06 : regime == "od" ? 0.02 : 0.0;
  const zimp::RobotParams robot = zimp::test::test_robot();
  const double front = zimp::test::standing_front_x(robot);
  const std::string log = out + "/session.lcmlog";
  {
    zimp::test::LogWriter w(log);
    // Like a real session: ZIMP_SESSION first, carrying the scenario's text.
    std::ifstream in(scenario);
    std::stringstream text;
    text << in.rdbuf();
    zimp::session_t header{};
    header.session_id = "fake-" + regime;
    header.source = zimp::session_t::SOURCE_SIM;
    header.scenario = s["name"].as<std::string>();
    header.configs = {zimp::config_file_t{"scenario.yaml", text.str(), ""}};
    header.n_configs = 1;
    w.write(zimp::channel::kSession, header);
    for (int k = 0; k < 200; ++k) {
      const zimp::aliengo_state_t st = zimp::test::standing_state(robot, k);
      w.write(zimp::channel::kAliengoState, st);
      const double margin = 0.10 - 0.01 * payload + amplitude * std::sin(2 * M_PI * k / 40.0);
      w.write(zimp::channel::kSimTruth, zimp::test::still_truth(st.utime, k, front - margin));
    }
  }
  std::cout << "{\"log\": \"" << log << "\"}\n";
  return 0;
}

// Check speed over a synthetic walking-rate log: 500 Hz ALIENGO_STATE, ARM_STATE,
// ALIENGO_COMMAND, ZIMP_WRENCH and SIM_TRUTH, 50 Hz ZIMP_PLAN with a 20-node horizon (the
// channel mix and sizes of a sim session). Reports bytes_per_second of log (target 100 MB/s).
//   build/release/checks/check_benchmark [--seconds S]
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <sstream>

#include "zimp/channels.hpp"
#include "zimp/checks/log_check.hpp"

namespace {

double g_seconds = 60.0;

template <typename T>
void write(lcm::LogFile& log, const std::string& channel, const T& msg) {
  std::vector<uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent e{};
  e.timestamp = msg.utime;
  e.channel = channel;
  e.datalen = static_cast<int32_t>(buf.size());
  e.data = buf.data();
  log.writeEvent(&e);
}

std::string make_log() {
  const std::string path = (std::filesystem::temp_directory_path() / "zimp_check_bench.lcmlog").string();
  lcm::LogFile log(path, "w");
  const int ticks = static_cast<int>(g_seconds * 500);
  for (int k = 0; k < ticks; ++k) {
    const int64_t t = 1'000'000 + 2000LL * k;
    const double phase = 2 * M_PI * 0.5 * k * 0.002;
    zimp::aliengo_state_t s{};
    s.utime = t;
    s.seq = k;
    s.base_position[0] = 0.1 * k * 0.002;
    s.base_position[2] = 0.35;
    s.base_orientation[0] = 1.0;
    s.imu_orientation[0] = 1.0;
    s.imu_accel[0] = 0.3 * std::sin(phase);
    s.imu_accel[2] = 9.81;
    for (int leg = 0; leg < 4; ++leg) {
      s.q[3 * leg] = 0.0;
      s.q[3 * leg + 1] = 0.9;
      s.q[3 * leg + 2] = -1.8;
      s.foot_contact[leg] = !(leg == (k / 250) % 4 && (k % 250) < 150);  // crawl: one foot swings
    }
    s.inputs = {zimp::input_ref_t{zimp::channel::kAliengoCommand, k - 1, t - 2000}};
    s.n_inputs = 1;
    write(log, zimp::channel::kAliengoState, s);
    zimp::arm_state_t a{};
    a.utime = t;
    a.seq = k;
    a.q[1] = -0.705;
    a.q[2] = 1.859;
    write(log, zimp::channel::kArmState, a);
    zimp::sim_truth_t tr{};
    tr.utime = t;
    tr.seq = k;
    tr.total_mass = 28.6;
    tr.com_position[0] = s.base_position[0] + 0.05;
    tr.com_position[2] = 0.33;
    tr.com_acceleration[0] = 0.3 * std::sin(phase);
    tr.ee_position[0] = s.base_position[0] + 0.6;
    tr.ee_position[2] = 0.33;
    write(log, zimp::channel::kSimTruth, tr);
    zimp::wrench_t w{};
    w.utime = t;
    w.seq = k;
    w.inputs = {zimp::input_ref_t{zimp::channel::kAliengoState, k, t}};
    w.n_inputs = 1;
    write(log, zimp::channel::kWrench, w);
    zimp::aliengo_command_t c{};
    c.utime = t;
    c.seq = k;
    c.inputs = {zimp::input_ref_t{zimp::channel::kAliengoState, k, t}};
    c.n_inputs = 1;
    write(log, zimp::channel::kAliengoCommand, c);
    if (k % 10 == 0) {
      zimp::plan_t p{};
      p.utime = t;
      p.seq = k / 10;
      p.solver = "ipopt";
      p.solve_time_s = 0.004;
      p.n_nodes = 20;
      p.grf.assign(20, std::vector<double>(12, 0.0));
      for (auto& node : p.grf) {
        for (int leg = 0; leg < 4; ++leg) node[static_cast<std::size_t>(3 * leg + 2)] = 70.0;
      }
      p.base_state.assign(20, std::vector<double>(12, 0.0));
      p.arm_state.assign(20, std::vector<double>(6, 0.0));
      p.zmp.assign(20, std::vector<double>(2, 0.0));
      p.margin.assign(20, 0.08);
      p.slack.assign(20, 0.0);
      p.contact.assign(20, std::vector<int8_t>(4, 1));
      p.inputs = {zimp::input_ref_t{zimp::channel::kAliengoState, k, t}};
      p.n_inputs = 1;
      write(log, zimp::channel::kPlan, p);
    }
  }
  return path;
}

void BM_CheckLog(benchmark::State& state) {
  static const std::string path = make_log();
  zimp::checks::LogCheckOptions o;
  o.log_path = path;
  o.config_dir = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs";
  long long bytes = 0;
  for (auto _ : state) {
    const auto r = zimp::checks::check_log(o);
    benchmark::DoNotOptimize(r.verdict.pass);
    bytes += r.stats.bytes;
  }
  state.SetBytesProcessed(bytes);
  state.counters["log_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}
BENCHMARK(BM_CheckLog)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--seconds") g_seconds = std::stod(argv[i + 1]);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}

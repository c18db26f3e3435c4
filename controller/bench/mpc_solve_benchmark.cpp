// Solve-time distribution of the Ipopt MPC at the configured horizon.
//
// The problems are the ones the controller builds while it walks in place on the stock config
// (standing robot state, crawl schedule running, SIM_TRUTH-like arm wrench): every contact
// combination of the gait appears. Each benchmark iteration solves the next problem with its
// warm start; the counters report the median and p99 over all iterations, in milliseconds, of
// the wall clock and of this thread's CPU time (the figure to trust on a shared machine).
//
//   build/release/controller/zimp_controller_bench [--benchmark_repetitions=N]
//   ZIMP_BENCH_GAIT=gait_circular_crawl_df08.yaml ... (another gait file from datasets/configs)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>

#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/step.hpp"
#include "zimp/core/leg_kinematics.hpp"

namespace zimp::controller {
namespace {

struct Recorded {
  MpcProblem problem;
  WarmStart warm;
};

// Passes every solve through and keeps a copy of what it was asked.
class RecordingSolver final : public MpcSolver {
 public:
  explicit RecordingSolver(const MpcSolver& inner) : inner_(inner) {}
  SolveResult solve(const MpcProblem& p, const WarmStart& w) const override {
    seen.push_back({p, w});
    return inner_.solve(p, w);
  }
  std::string name() const override { return inner_.name(); }
  mutable std::vector<Recorded> seen;

 private:
  const MpcSolver& inner_;
};

// CPU time of this thread: on a shared machine the wall clock also counts other people's jobs.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::vector<Recorded> capture_problems() {
  const std::string dir = std::string(ZIMP_SOURCE_DIR) + "/datasets/configs/";
  const char* gait = std::getenv("ZIMP_BENCH_GAIT");
  const ControllerParams p =
      load_controller_params(dir + "controller.yaml", "", dir + (gait != nullptr ? gait : "gait_back_diagonal_crawl_df07.yaml"));
  IpoptMpcSolver ipopt;
  RecordingSolver rec(ipopt);
  ControllerState state;
  aliengo_state_t s{};
  s.base_orientation[0] = 1;
  s.base_position[2] = -leg_foot_position(p.robot, Leg::FR, p.robot.standing_joints).z() + p.robot.foot_radius;
  for (int i = 0; i < 12; ++i) s.q[i] = p.robot.standing_joints[i % 3];
  teleop_t start{};
  start.seq = 1;
  start.command = teleop_t::COMMAND_START;
  start.base_velocity[0] = 0.1;
  sim_truth_t truth{};
  truth.arm_base_force[2] = -(p.arm_and_payload_mass * kGravity);
  truth.arm_base_torque[1] = 2.0;
  for (int k = 0; k < 500 * 8; ++k) {  // 8 s: four gait cycles
    s.seq = k;
    s.utime = 1'000'000 + 2000 * k;
    truth.utime = s.utime;
    ControllerInputs in{&s, nullptr, nullptr, &truth, &start, nullptr, std::nullopt};
    step(p, state, in, rec);
  }
  return rec.seen;
}

void BM_IpoptMpcSolve(benchmark::State& st) {
  static const std::vector<Recorded> problems = capture_problems();
  const IpoptMpcSolver solver;
  std::vector<double> ms, cpu_ms;
  std::size_t i = 0, failures = 0;
  double iterations = 0;
  for (auto _ : st) {
    const Recorded& r = problems[i++ % problems.size()];
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_ms();
    const SolveResult res = solver.solve(r.problem, r.warm);
    cpu_ms.push_back(thread_cpu_ms() - c0);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    failures += res.status == SolveStatus::Ok ? 0 : 1;
    iterations += res.iterations;
    benchmark::DoNotOptimize(res);
  }
  st.counters["median_ms"] = percentile(ms, 0.5);
  st.counters["p99_ms"] = percentile(ms, 0.99);
  st.counters["cpu_median_ms"] = percentile(cpu_ms, 0.5);
  st.counters["cpu_p99_ms"] = percentile(cpu_ms, 0.99);
  st.counters["cpu_max_ms"] = percentile(cpu_ms, 1.0);
  st.counters["iterations_mean"] = iterations / static_cast<double>(ms.size());
  st.counters["failures"] = static_cast<double>(failures);
  st.counters["horizon"] = problems.front().problem.horizon();
  st.counters["problems"] = static_cast<double>(problems.size());
}
BENCHMARK(BM_IpoptMpcSolve)->Iterations(200)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zimp::controller

BENCHMARK_MAIN();

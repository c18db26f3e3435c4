// The structured MPC solver against Ipopt, both in the same run, on the problems of walking
// sessions (controller/README.md "The structured solver"). The problems come from closed-loop
// walks on the MuJoCo plant: back-diagonal and circular crawl (duty 0.8), 2 kg under the
// Table I impulse train and 5 kg under the 20 N sinusoid, at horizons 10, 20 and 30; and the
// same problems grown to the ARMPC's 18 states with the core arm model.
//
// Each benchmark solves every problem once with each solver, each solver in a pass of its own
// over the set, the structured one first, each with the warm start the controller gave it; the
// counters are thread CPU time in ms (the figure to trust on a shared machine), the median
// speed-up, mean iterations, failures, and how far the two answers are apart (cost relative,
// largest input difference in N, structured violation).
//
//   build/release/tests/controller/zimp_mpc_solver_bench [--benchmark_filter=SolversH20]
//   ZIMP_BENCH_WALK_S=6 (seconds of walking per session, default 6)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>

#include "controller_fixtures.hpp"
#include "mpc_capture.hpp"
#include "zimp/common/sha256.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/structured_solver.hpp"

namespace zimp::test {
namespace {

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

const std::vector<CapturedProblem>& problems(int horizon) {
  static std::map<int, std::vector<CapturedProblem>> by_horizon;
  auto& set = by_horizon[horizon];
  if (!set.empty()) return set;
  const char* env = std::getenv("ZIMP_BENCH_WALK_S");
  const double walk_s = env != nullptr ? std::atof(env) : 6.0;
  for (const WalkRun& run : benchmark_walks(walk_s)) {
    controller::ControllerParams params = stock_controller(run.gait_file);
    params.mpc.horizon = horizon;
    for (CapturedProblem& c : capture_walk(params, run)) set.push_back(std::move(c));
  }
  return set;
}

const std::vector<CapturedProblem>& armpc_problems() {
  static std::vector<CapturedProblem> set;
  if (!set.empty()) return set;
  const double dt = stock_controller().mpc.dt;
  for (const CapturedProblem& c : problems(20)) {
    CapturedProblem grown{armpc_shaped(c.problem, 2.0, dt), c.warm};
    for (Eigen::VectorXd& x : grown.warm.guess.x) x.conservativeResizeLike(Eigen::VectorXd::Zero(grown.problem.nx()));
    set.push_back(std::move(grown));
  }
  return set;
}

// A digest of the answers' bits (common's SHA-256 over every input, state and slack and the
// iteration count), printed as the benchmark's label: a change to the solver meant to keep its
// arithmetic shows the same digest.
struct Digest {
  std::string bytes;
  void add_bytes(const void* data, std::size_t size) { bytes.append(static_cast<const char*>(data), size); }
  void add(const controller::SolveResult& r) {
    for (const auto* part : {&r.solution.u, &r.solution.x}) {
      for (const Eigen::VectorXd& v : *part) add_bytes(v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
    }
    add_bytes(r.solution.slack.data(), sizeof(double) * r.solution.slack.size());
    add_bytes(&r.iterations, sizeof r.iterations);
  }
  std::string label() const { return "digest " + sha256_hex(bytes).substr(0, 16); }
};

// Each solver in a pass of its own over the problems (as the controller calls it: one solve
// after another), the structured one first; the agreement from the answers of both passes.
// Interleaved, each structured solve came right after an Ipopt solve and paid for the branch
// predictors and caches Ipopt left (controller/README.md).
void compare(benchmark::State& st, const std::vector<CapturedProblem>& set) {
  const controller::StructuredMpcSolver structured;
  const controller::IpoptMpcSolver ipopt;  // the controller's options (tol 1e-6)
  structured.reserve(set.front().problem.horizon());
  std::vector<double> s_ms, i_ms;
  double s_iter = 0, i_iter = 0, cost_rel = 0, input_diff = 0, violation = 0;
  int s_fail = 0, i_fail = 0;
  Digest digest;
  for (auto _ : st) {
    std::vector<controller::SolveResult> answers(set.size());
    controller::SolveResult s;  // one result, sized by the first solve
    for (std::size_t k = 0; k < set.size(); ++k) {
      const double t0 = thread_cpu_ms();
      structured.solve_into(set[k].problem, set[k].warm, s);
      s_ms.push_back(thread_cpu_ms() - t0);
      answers[k] = s;
      digest.add(s);
      s_iter += s.iterations;
      s_fail += s.status == controller::SolveStatus::Ok ? 0 : 1;
    }
    for (std::size_t k = 0; k < set.size(); ++k) {
      const CapturedProblem& c = set[k];
      const double t0 = thread_cpu_ms();
      const controller::SolveResult i = ipopt.solve(c.problem, c.warm);
      i_ms.push_back(thread_cpu_ms() - t0);
      i_iter += i.iterations;
      i_fail += i.status == controller::SolveStatus::Ok ? 0 : 1;
      const controller::SolveResult& mine = answers[k];
      if (mine.status == controller::SolveStatus::Ok && i.status == controller::SolveStatus::Ok) {
        const double fs = controller::mpc_objective(c.problem, mine.solution), fi = controller::mpc_objective(c.problem, i.solution);
        cost_rel = std::max(cost_rel, std::abs(fs - fi) / std::max(1.0, std::abs(fi)));
        for (std::size_t j = 0; j < mine.solution.u.size(); ++j) {
          input_diff = std::max(input_diff, (mine.solution.u[j] - i.solution.u[j]).cwiseAbs().maxCoeff());
        }
        violation = std::max(violation, controller::mpc_violation(c.problem, mine.solution).max());
      }
    }
    benchmark::DoNotOptimize(answers);
  }
  const auto n = static_cast<double>(s_ms.size());
  st.counters["problems"] = static_cast<double>(set.size());
  st.counters["nx"] = set.front().problem.nx();
  st.counters["structured_median_ms"] = percentile(s_ms, 0.5);
  st.counters["structured_p99_ms"] = percentile(s_ms, 0.99);
  st.counters["structured_iterations"] = s_iter / n;
  st.counters["structured_failures"] = s_fail;
  st.SetLabel(digest.label());
  st.counters["ipopt_median_ms"] = percentile(i_ms, 0.5);
  st.counters["ipopt_p99_ms"] = percentile(i_ms, 0.99);
  st.counters["ipopt_iterations"] = i_iter / n;
  st.counters["ipopt_failures"] = i_fail;
  st.counters["speedup_median"] = percentile(i_ms, 0.5) / std::max(percentile(s_ms, 0.5), 1e-9);
  st.counters["max_rel_cost_diff"] = cost_rel;
  st.counters["max_input_diff_n"] = input_diff;
  st.counters["max_violation"] = violation;
}

// The structured solver alone, ten passes over the problems: for profiling it (perf record ...
// --benchmark_filter=StructuredH20), where Ipopt's ~60x more samples would bury it, and for a
// speed change meant to keep the bits (its digest). The figures to report are the Solvers* ones.
void structured_only(benchmark::State& st, const std::vector<CapturedProblem>& set) {
  const controller::StructuredMpcSolver structured;
  structured.reserve(set.front().problem.horizon());
  std::vector<double> ms;
  double iterations = 0;
  std::size_t next = 0;
  controller::SolveResult s;
  Digest digest;
  for (auto _ : st) {
    const CapturedProblem& c = set[next++ % set.size()];
    const double t0 = thread_cpu_ms();
    structured.solve_into(c.problem, c.warm, s);
    ms.push_back(thread_cpu_ms() - t0);
    iterations += s.iterations;
    if (next <= set.size()) digest.add(s);  // the first pass's answers
    benchmark::DoNotOptimize(s);
  }
  st.SetLabel(digest.label());
  st.counters["structured_median_ms"] = percentile(ms, 0.5);
  st.counters["structured_p99_ms"] = percentile(ms, 0.99);
  st.counters["structured_iterations"] = iterations / static_cast<double>(ms.size());
}

void BM_StructuredH20(benchmark::State& st) { structured_only(st, problems(20)); }
void BM_StructuredArmpc18(benchmark::State& st) { structured_only(st, armpc_problems()); }

void BM_SolversH10(benchmark::State& st) { compare(st, problems(10)); }
void BM_SolversH20(benchmark::State& st) { compare(st, problems(20)); }
void BM_SolversH30(benchmark::State& st) { compare(st, problems(30)); }
void BM_SolversArmpc18(benchmark::State& st) { compare(st, armpc_problems()); }

}  // namespace
}  // namespace zimp::test

int main(int argc, char** argv) {
  using namespace zimp::test;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // One iteration: both passes over the whole set.
  benchmark::RegisterBenchmark("SolversH10", BM_SolversH10)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("SolversH20", BM_SolversH20)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("SolversH30", BM_SolversH30)->Iterations(1)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("SolversArmpc18", BM_SolversArmpc18)->Iterations(1)->Unit(benchmark::kMillisecond);
  constexpr int kStructuredPasses = 10;
  const int h20 = static_cast<int>(problems(20).size());
  benchmark::RegisterBenchmark("StructuredH20", BM_StructuredH20)->Iterations(kStructuredPasses * h20)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("StructuredArmpc18", BM_StructuredArmpc18)
      ->Iterations(kStructuredPasses * static_cast<int>(armpc_problems().size()))
      ->Unit(benchmark::kMillisecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// zimp analyze solvers --log LOG [--config FILE [--robot FILE] [--gait FILE]] [--json]
//
// Rebuilds every MPC problem of a recorded session by running the controller's step over the
// log's recorded inputs (each ALIENGO_COMMAND names the messages it was computed from; they are
// fed again, in order, in process), then solves each problem with the structured solver and with
// Ipopt at the reference tolerance and compares the answers (controller/README.md "The
// structured solver"). Each solver is timed in a pass of its own over the problems (as the
// controller calls it: one solve after another), not interleaved with the other: an Ipopt solve
// between two structured ones leaves them its branch predictors and caches. The log's own
// ZIMP_PLAN solve times (what the controller measured in the session) are reported beside them.
// Exit 1 when they disagree beyond the tolerances of issue 10.

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "analyze_verbs.hpp"
#include "zimp/cli/analyze.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"
#include "zimp/controller/ipopt_solver.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/controller/solvers.hpp"
#include "zimp/controller/step.hpp"
#include "zimp/controller/structured_solver.hpp"
#include "zimp/core/config.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/safe_decode.hpp"
#include "zimp/session_t.hpp"

namespace zimp::cli {
namespace {

// The agreement issue 10 asks of the two solvers on every problem.
constexpr double kCostTolerance = 1e-5;      // relative
constexpr double kInputTolerance = 1e-3;     // N
constexpr double kViolationTolerance = 1e-6;

struct SolversOptions {
  std::string log;
  std::string config, robot, gait;
  double ipopt_tolerance = 1e-12;
  bool json = false;
};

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

// Keeps the problems the controller asked its solver, passing them to the one it ran with.
class CapturingSolver final : public controller::MpcSolver {
 public:
  explicit CapturingSolver(const controller::MpcSolver& inner) : inner_(inner) {}
  controller::SolveResult solve(const controller::MpcProblem& p, const controller::WarmStart& w) const override {
    problems.push_back({p, w});
    return inner_.solve(p, w);
  }
  std::string name() const override { return inner_.name(); }
  mutable std::vector<std::pair<controller::MpcProblem, controller::WarmStart>> problems;

 private:
  const controller::MpcSolver& inner_;
};

// The recorded config whose single top-level key is `key` (controller, robot, gait, scenario).
std::vector<const config_file_t*> configs_with_key(const session_t& s, const std::string& key) {
  std::vector<const config_file_t*> out;
  for (const config_file_t& c : s.configs) {
    try {
      const YAML::Node doc = YAML::Load(c.text);
      if (doc.IsMap() && doc[key]) out.push_back(&c);
    } catch (const YAML::Exception&) {
    }
  }
  return out;
}

// The controller's parameters as recorded in the session: its controller, robot and gait files
// (the gait the scenario names when there are several).
controller::ControllerParams params_from_session(const session_t& s, const std::string& log) {
  const auto one = [&](const std::string& key) -> const config_file_t& {
    const auto found = configs_with_key(s, key);
    if (found.empty()) throw InputError(log + ": ZIMP_SESSION holds no " + key + " config (pass --config)");
    return *found.front();
  };
  const config_file_t& ctl = one("controller");
  const config_file_t& robot = one("robot");
  const auto gaits = configs_with_key(s, "gait");
  const config_file_t* gait = gaits.empty() ? nullptr : gaits.front();
  if (gaits.size() > 1) {
    const auto scenarios = configs_with_key(s, "scenario");
    std::string wanted;
    if (!scenarios.empty()) {
      const YAML::Node sc = YAML::Load(scenarios.front()->text)["scenario"];
      if (sc["gait"]) wanted = std::filesystem::path(sc["gait"].as<std::string>()).filename().string();
    }
    for (const config_file_t* g : gaits) {
      if (std::filesystem::path(g->name).filename().string() == wanted) gait = g;
    }
  }
  if (gait == nullptr) throw InputError(log + ": ZIMP_SESSION holds no gait config (pass --gait)");
  // The arm file the controller config names (static_arm.arm_config), among the recorded ones.
  const std::string arm_name =
      std::filesystem::path(controller::parse_controller_config_files(ctl.text, ctl.name).arm_config).filename().string();
  const config_file_t* arm = nullptr;
  for (const config_file_t* a : configs_with_key(s, "arm")) {
    if (std::filesystem::path(a->name).filename().string() == arm_name) arm = a;
  }
  if (arm == nullptr) throw InputError(log + ": ZIMP_SESSION holds no arm config " + arm_name + " (pass --config)");
  // The payload and regime the session gave the controller: its scenario's (zimp session passes them).
  double payload_kg = -1.0;
  std::string regime;
  if (const auto scenarios = configs_with_key(s, "scenario"); !scenarios.empty()) {
    const YAML::Node sc = YAML::Load(scenarios.front()->text)["scenario"];
    if (sc["payload"]) payload_kg = sc["payload"].as<double>();
    if (sc["regime"]) regime = sc["regime"].as<std::string>();
  }
  return controller::parse_controller_config(ctl.text, ctl.name, parse_robot_config(robot.text, robot.name),
                                             parse_gait_config(gait->text, gait->name), parse_arm_config(arm->text, arm->name),
                                             payload_kg, regime);
}

// The latest messages of one channel by seq, old ones dropped: a command names recent inputs.
template <typename T>
struct Recent {
  std::map<std::int64_t, T> by_seq;
  void add(const T& m) {
    by_seq[m.seq] = m;
    while (by_seq.size() > 2000) by_seq.erase(by_seq.begin());
  }
  const T* find(std::int64_t seq) const {
    const auto it = by_seq.find(seq);
    return it == by_seq.end() ? nullptr : &it->second;
  }
};

struct Replayed {
  std::vector<std::pair<controller::MpcProblem, controller::WarmStart>> problems;
  std::size_t commands = 0;
  double log_duration_s = 0.0;
  std::vector<double> recorded_solve_ms;  // ZIMP_PLAN.solve_time_s, as the session's node measured them
  std::string recorded_solver;            // ZIMP_PLAN.solver of the last plan
};

// Feeds step() the inputs each recorded ALIENGO_COMMAND names, in the log's order.
Replayed replay_controller(const std::string& path, const std::optional<controller::ControllerParams>& given) {
  recorder::LogReader reader(path);
  std::optional<controller::ControllerParams> params = given;
  Recent<aliengo_state_t> states;
  Recent<arm_state_t> arms;
  Recent<wrench_t> wrenches;
  Recent<teleop_t> teleops;
  Recent<terrain_t> terrains;
  std::optional<double> pending_solve_time;  // of the plan recorded at the last tick
  std::int64_t last_plan_utime = -1, first_utime = -1, last_utime = -1;
  controller::ControllerState state;
  std::unique_ptr<controller::MpcSolver> solver;
  std::unique_ptr<CapturingSolver> capture;
  Replayed out;
  while (const recorder::LogEvent* ev = reader.next()) {
    const std::string channel(ev->channel);
    const auto decode = [&](auto& msg) { return safe_decode(ev->data, ev->size, msg); };
    if (channel == channel::kSession && !params) {
      session_t s;
      if (decode(s)) params = params_from_session(s, path);
    } else if (channel == channel::kAliengoState) {
      aliengo_state_t m;
      if (decode(m)) states.add(m);
    } else if (channel == channel::kArmState) {
      arm_state_t m;
      if (decode(m)) arms.add(m);
    } else if (channel == channel::kWrench) {
      wrench_t m;
      if (decode(m)) wrenches.add(m);
    } else if (channel == channel::kTeleop) {
      teleop_t m;
      if (decode(m)) teleops.add(m);
    } else if (channel == channel::kTerrain) {
      terrain_t m;
      if (decode(m)) terrains.add(m);
    } else if (channel == channel::kPlan) {
      plan_t m;
      if (decode(m)) {
        pending_solve_time = m.solve_time_s;
        last_plan_utime = m.utime;
        out.recorded_solve_ms.push_back(1e3 * m.solve_time_s);
        out.recorded_solver = m.solver;
      }
    } else if (channel == channel::kAliengoCommand) {
      aliengo_command_t cmd;
      if (!decode(cmd) || cmd.inputs.empty() || cmd.inputs.front().channel != channel::kAliengoState) continue;
      if (!params) throw InputError(path + ": no ZIMP_SESSION before the first command (pass --config)");
      if (!solver) {
        solver = controller::make_mpc_solver(params->mpc);
        capture = std::make_unique<CapturingSolver>(*solver);
      }
      const aliengo_state_t* s = states.find(cmd.inputs.front().seq);
      if (s == nullptr) continue;
      controller::ControllerInputs in;
      in.state = s;
      for (const input_ref_t& r : cmd.inputs) {
        if (r.channel == channel::kArmState) in.arm = arms.find(r.seq);
        if (r.channel == channel::kWrench) in.wrench = wrenches.find(r.seq);
        if (r.channel == channel::kTeleop) in.teleop = teleops.find(r.seq);
        if (r.channel == channel::kTerrain) in.terrain = terrains.find(r.seq);
      }
      // The measured time of the solve one tick before, as the node gave it.
      if (pending_solve_time && last_plan_utime < s->utime) in.last_solve_time_s = pending_solve_time;
      pending_solve_time.reset();
      controller::step(*params, state, in, *capture);
      ++out.commands;
      if (first_utime < 0) first_utime = s->utime;
      last_utime = s->utime;
    }
  }
  if (!params) throw InputError(path + ": no ZIMP_SESSION event (pass --config)");
  if (out.commands == 0) throw InputError(path + ": no ALIENGO_COMMAND naming an ALIENGO_STATE: nothing to replay");
  out.log_duration_s = 1e-6 * static_cast<double>(last_utime - first_utime);
  if (capture) out.problems = std::move(capture->problems);
  return out;
}

struct SolverFigures {
  std::vector<double> ms;
  double iterations = 0;
  int failures = 0;
  nlohmann::json json(std::size_t n) const {
    return {{"median_ms", percentile(ms, 0.5)},
            {"p99_ms", percentile(ms, 0.99)},
            {"mean_iterations", n > 0 ? iterations / static_cast<double>(n) : 0.0},
            {"failures", failures}};
  }
};

int run_solvers(const SolversOptions& opt) {
  std::optional<controller::ControllerParams> given;
  if (!opt.config.empty()) given = controller::load_controller_params(opt.config, opt.robot, opt.gait);
  const Replayed r = replay_controller(opt.log, given);
  if (r.problems.empty()) throw InputError(opt.log + ": the controller built no MPC problem over this log (it never walked)");

  const controller::StructuredMpcSolver structured;
  structured.reserve(r.problems.front().first.horizon());  // its stages sized before the first timed solve
  controller::IpoptOptions io;
  io.tolerance = opt.ipopt_tolerance;
  io.max_iterations = 300;
  const controller::IpoptMpcSolver ipopt(io);
  SolverFigures fs, fi;
  double cost_diff = 0, input_diff = 0, violation = 0;
  const std::size_t n = r.problems.size();
  const auto progress = [&](const char* what, std::size_t k) {
    if (!opt.json && (k + 1) % std::max<std::size_t>(1, n / 10) == 0) {
      std::cerr << "analyze solvers: " << what << " " << (k + 1) << " of " << n << " problems\n";
    }
  };
  // The structured pass first, its answers kept for the comparison after Ipopt's pass.
  std::vector<controller::SolveResult> answers(n);
  controller::SolveResult s;  // solved into one result (sized by the first solve), copied after the clock
  for (std::size_t k = 0; k < n; ++k) {
    const auto& [problem, warm] = r.problems[k];
    const double t0 = thread_cpu_ms();
    structured.solve_into(problem, warm, s);
    fs.ms.push_back(thread_cpu_ms() - t0);
    answers[k] = s;
    fs.iterations += answers[k].iterations;
    fs.failures += answers[k].status == controller::SolveStatus::Ok ? 0 : 1;
    progress("structured", k);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto& [problem, warm] = r.problems[k];
    const double t0 = thread_cpu_ms();
    const controller::SolveResult i = ipopt.solve(problem, warm);
    fi.ms.push_back(thread_cpu_ms() - t0);
    const controller::SolveResult& mine = answers[k];
    fi.iterations += i.iterations;
    fi.failures += i.status == controller::SolveStatus::Ok ? 0 : 1;
    if (mine.status == controller::SolveStatus::Ok && i.status == controller::SolveStatus::Ok) {
      const double a = controller::mpc_objective(problem, mine.solution), b = controller::mpc_objective(problem, i.solution);
      cost_diff = std::max(cost_diff, std::abs(a - b) / std::max(1.0, std::abs(b)));
      for (std::size_t j = 0; j < mine.solution.u.size(); ++j) {
        input_diff = std::max(input_diff, (mine.solution.u[j] - i.solution.u[j]).cwiseAbs().maxCoeff());
      }
      violation = std::max(violation, controller::mpc_violation(problem, mine.solution).max());
    }
    progress("ipopt", k);
  }
  const bool agree = fs.failures == 0 && fi.failures == 0 && cost_diff <= kCostTolerance && input_diff <= kInputTolerance &&
                     violation <= kViolationTolerance;
  nlohmann::json out;
  out["log"] = opt.log;
  out["commands"] = r.commands;
  out["log_duration_s"] = r.log_duration_s;
  out["problems"] = n;
  out["horizon"] = r.problems.front().first.horizon();
  out["nx"] = r.problems.front().first.nx();
  out["structured"] = fs.json(n);
  out["ipopt"] = fi.json(n);
  out["ipopt"]["tolerance"] = opt.ipopt_tolerance;
  // What the session's node measured (its clock: thread CPU time in lockstep sessions, wall time
  // live; the call to solve(), the result's allocation in it), null without plans.
  out["recorded"] = nullptr;
  if (!r.recorded_solve_ms.empty()) {
    out["recorded"] = {{"solver", r.recorded_solver},
                       {"plans", r.recorded_solve_ms.size()},
                       {"median_ms", percentile(r.recorded_solve_ms, 0.5)},
                       {"p99_ms", percentile(r.recorded_solve_ms, 0.99)}};
  }
  out["speedup_median"] = percentile(fi.ms, 0.5) / std::max(percentile(fs.ms, 0.5), 1e-9);
  out["max_rel_cost_diff"] = cost_diff;
  out["max_input_diff_n"] = input_diff;
  out["max_violation"] = violation;
  out["agree"] = agree;
  out["tolerances"] = {{"rel_cost", kCostTolerance}, {"input_n", kInputTolerance}, {"violation", kViolationTolerance}};
  if (opt.json) {
    print_json(out);
  } else {
    std::cout << n << " problems (horizon " << out["horizon"] << ", " << out["nx"] << " states) from " << r.commands
              << " commands over " << r.log_duration_s << " s\n"
              << "structured: median " << percentile(fs.ms, 0.5) << " ms, p99 " << percentile(fs.ms, 0.99) << " ms, "
              << out["structured"]["mean_iterations"] << " iterations, " << fs.failures << " failures\n"
              << "ipopt (tol " << opt.ipopt_tolerance << "): median " << percentile(fi.ms, 0.5) << " ms, p99 "
              << percentile(fi.ms, 0.99) << " ms, " << out["ipopt"]["mean_iterations"] << " iterations, " << fi.failures
              << " failures\n"
              << (r.recorded_solve_ms.empty()
                      ? std::string("no plans recorded in the session\n")
                      : "recorded in the session (" + r.recorded_solver + "): median " +
                            std::to_string(percentile(r.recorded_solve_ms, 0.5)) + " ms, p99 " +
                            std::to_string(percentile(r.recorded_solve_ms, 0.99)) + " ms over " +
                            std::to_string(r.recorded_solve_ms.size()) + " plans\n")
              << "speed-up (medians) " << out["speedup_median"] << "; largest cost difference " << cost_diff
              << " (relative), input difference " << input_diff << " N, violation " << violation << ": "
              << (agree ? "agree" : "DISAGREE") << "\n";
  }
  return agree ? kExitOk : kExitFailed;
}

}  // namespace

void register_analyze_solvers(CLI::App& analyze, int& exit_code) {
  auto opt = std::make_shared<SolversOptions>();
  CLI::App* sub = analyze.add_subcommand(
      "solvers", "every MPC problem of a session, rebuilt from its log, solved by the structured solver and by Ipopt");
  sub->add_option("--log", opt->log, "session log (its ZIMP_SESSION gives the controller's configs)")->required();
  sub->add_option("--config", opt->config, "controller YAML instead of the session's");
  sub->add_option("--robot", opt->robot, "with --config: robot YAML instead of the one it names");
  sub->add_option("--gait", opt->gait, "with --config: gait YAML instead of the one it names");
  sub->add_option("--ipopt-tolerance", opt->ipopt_tolerance, "Ipopt's tolerance for the reference answers")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--json", opt->json, "print one JSON document");
  sub->callback([opt, &exit_code] { exit_code = run_solvers(*opt); });
}

}  // namespace zimp::cli

#include "zimp/controller/node.hpp"

#include <chrono>
#include <ctime>
#include <utility>

#include "zimp/controller/messages.hpp"
#include "zimp/controller/solvers.hpp"

namespace zimp::controller {
namespace {

template <typename T>
const T* ptr(const std::optional<T>& o) {
  return o ? &*o : nullptr;
}

double seconds_on(SolveClock clock) {
  if (clock == SolveClock::Wall) return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One solve and its time on `clock` (the tick's solve and the one beside the ticks alike).
SolveResult timed_solve(const MpcSolver& solver, SolveClock clock, const MpcProblem& problem, const WarmStart& warm,
                        double& elapsed_s) {
  const double t0 = seconds_on(clock);
  SolveResult r = solver.solve(problem, warm);
  elapsed_s = seconds_on(clock) - t0;
  return r;
}

}  // namespace

// The solver as step() sees it, timing each solve on the node's clock: the clock is read around
// the solves only (a thread-CPU clock read is a system call; twice a tick it was 2.6 % of a
// lockstep session's time).
class ControllerNode::TimedSolver final : public MpcSolver {
 public:
  TimedSolver(const MpcSolver& inner, SolveClock clock) : inner_(inner), clock_(clock) {}
  SolveResult solve(const MpcProblem& problem, const WarmStart& warm) const override {
    double elapsed = 0.0;
    SolveResult r = timed_solve(inner_, clock_, problem, warm, elapsed);
    elapsed_s_ = elapsed;
    return r;
  }
  std::string name() const override { return inner_.name(); }
  // The last solve's time, once (nullopt when none ran since the last take).
  std::optional<double> take_elapsed() const { return std::exchange(elapsed_s_, std::nullopt); }

 private:
  const MpcSolver& inner_;
  SolveClock clock_;
  mutable std::optional<double> elapsed_s_;
};

ControllerNode::ControllerNode(ControllerParams params, SolveClock clock, SolveExecution execution)
    : params_(std::move(params)),
      clock_(clock),
      execution_(execution),
      solver_(make_mpc_solver(params_.mpc)),
      timed_(std::make_unique<TimedSolver>(*solver_, clock_)) {}

ControllerNode::~ControllerNode() {
  if (!worker_.joinable()) return;
  if (in_flight_) wait_for_solve();
  stopping_ = true;
  start_.release();
  worker_.join();
}

void ControllerNode::solve_job() {
  job_.finished.result = timed_solve(*solver_, clock_, job_.request.problem, job_.request.warm, job_.elapsed_s);
}

void ControllerNode::solve_thread() {
  for (;;) {
    start_.acquire();
    if (stopping_) return;
    solve_job();
    done_.release();
  }
}

void ControllerNode::start_solve(SolveRequest request, std::optional<double> recorded_solve_time_s) {
  // A step asks again before the last request's tick only after dropping that plan (damping,
  // then a new start): that solve is waited for and its solution discarded.
  if (in_flight_) wait_for_solve();
  job_.finished.plan_seq = request.plan_seq;
  job_.request = std::move(request);
  job_.recorded_solve_time_s = recorded_solve_time_s;
  job_.ticks_left = params_.mpc.apply_after_ticks;
  in_flight_ = true;
  if (execution_ == SolveExecution::Inline) {
    solve_job();
    return;
  }
  if (!worker_.joinable()) worker_ = std::thread([this] { solve_thread(); });
  start_.release();
}

void ControllerNode::wait_for_solve() {
  if (execution_ == SolveExecution::Thread) {
    // A tick has nothing else to do meanwhile, so it polls for the first while: a blocked
    // thread's wake-up cost 0.1 ms (measured when lockstep sessions still solved on the thread;
    // live, the 2 ms loop is as short of it).
    bool done = false;
    for (int i = 0; i < 20000 && !done; ++i) done = done_.try_acquire();
    if (!done) done_.acquire();
  }
  in_flight_ = false;
}

NodeOutputs ControllerNode::on_state(const aliengo_state_t& msg, std::optional<double> recorded_solve_time_s) {
  last_state_utime_ = msg.utime;
  ControllerInputs in{&msg, ptr(arm_), ptr(wrench_), ptr(teleop_), ptr(terrain_), last_solve_time_s_};
  last_solve_time_s_.reset();  // each solve's time is given once, to the tick after it
  std::optional<double> finished_time_s;
  if (in_flight_ && --job_.ticks_left <= 0) {
    wait_for_solve();  // its tick: the plan is applied now, however long the solve took
    in.finished_solve = &job_.finished;
    finished_time_s = job_.recorded_solve_time_s.value_or(job_.elapsed_s);
  }
  ControllerOutputs out = step(params_, state_, in, *timed_);
  const std::optional<double> solved_s = timed_->take_elapsed();
  const double elapsed = finished_time_s ? *finished_time_s : recorded_solve_time_s.value_or(solved_s.value_or(0.0));
  if (out.plan) {
    out.plan->solve_time_s = elapsed;  // measured here (or given by the log) so that replay reads it as data
    last_solve_time_s_ = elapsed;
  }
  if (out.solve_request) start_solve(std::move(*out.solve_request), recorded_solve_time_s);
  return {std::move(out.events), std::move(out.gait), std::move(out.plan), std::move(out.command)};
}

event_t ControllerNode::refused(const std::string& channel, std::size_t size) {
  // Stamped with the last state's time: the node's only clock is its inputs.
  return make_event(state_.event_seq++, last_state_utime_, "message_refused",
                    channel + ": " + std::to_string(size) + " bytes that are not one intact message of its type", {},
                    static_cast<double>(size));
}

}  // namespace zimp::controller

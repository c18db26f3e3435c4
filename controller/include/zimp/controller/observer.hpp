#pragma once
// The end-effector wrench observer (the zimp-observer node's step function): the disturbance
// force on the arm's end-effector from the three passive joints' encoders, the known springs and
// dampers, and the arm's inertia on the moving base, as a generalised-momentum observer (De Luca
// and Mattone, 2005): with p = M(q) dq,
//
//   r_k = K (p_k - p_0 - sum_j (tau_j + r_{j-1}) dt_j),  tau = spring-damper + gravity + 0.5 dq' dM/dq dq
//
// r follows the joint torque of the unknown force with a first-order lag of bandwidth K, with no
// joint acceleration needed; the force is J^-T r (damped near a singular arm). The base enters
// as the field the arm feels in the base frame: gravity minus the mount's acceleration, from the
// IMU's specific force and the gyro's centripetal term (the terms in the base's angular
// acceleration and the arm's Coriolis coupling to the base's rotation are left out).
//
// Parameters, state and the step apart, as in controller/step.hpp: the same inputs give the same
// outputs, bit for bit; time comes from the messages' utime.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "zimp/aliengo_state_t.hpp"
#include "zimp/arm_state_t.hpp"
#include "zimp/core/params.hpp"
#include "zimp/event_t.hpp"
#include "zimp/wrench_t.hpp"

namespace zimp::controller {

inline constexpr const char* kObserverNodeName = "zimp-observer";

struct ObserverParams {
  ArmParams arm;
  double payload_kg{};
  ArmJointSprings springs;    // of the arm set-up (payload, regime): core's make_arm_setup
  double gain{};              // K, 1/s
  double jacobian_damping{};  // m: damped least squares for J^-T
  double stale_after_s{};     // the arm state may be this much older than the base state
};

// Reads the `observer:` section; arm_config is resolved by the caller (node_config).
struct ObserverConfigFiles {
  std::string arm_config;
};
ObserverConfigFiles parse_observer_config_files(const std::string& yaml_text, const std::string& source);
// payload_kg / regime: the scenario's, when given (>= 0 / non-empty), else the file's.
ObserverParams parse_observer_config(const std::string& yaml_text, const std::string& source, const ArmParams& arm,
                                     double payload_kg = -1.0, const std::string& regime = "");

struct ObserverState {
  bool running = false;       // false: the next good input starts the integral again
  int64_t last_utime = 0;     // of the last base state used
  int64_t wrench_seq = 0;
  int64_t event_seq = 0;
  Vec3 initial_momentum = Vec3::Zero();
  Vec3 integral = Vec3::Zero();
  Vec3 residual = Vec3::Zero();  // r, N m: the estimated joint torque of the disturbance
  Vec3 last_torque = Vec3::Zero();  // tau at the last step (the integral's next increment)
};

struct ObserverInputs {
  const aliengo_state_t* base = nullptr;  // the tick's state: IMU, base pose
  const arm_state_t* arm = nullptr;       // the newest arm state
};

struct ObserverOutputs {
  std::optional<wrench_t> wrench;  // none while an input is missing or refused
  std::vector<event_t> events;     // observer_reset: why the estimate started again
};

// One step per base state (the last message of a sim tick; the tick's ARM_STATE comes before it).
ObserverOutputs observer_step(const ObserverParams& p, ObserverState& state, const ObserverInputs& in);

// The zimp-observer node without its transport: the newest ARM_STATE kept, one observer_step per
// ALIENGO_STATE. The LCM shell (observer_node/main.cpp), its replay mode and the in-process
// session run this.
class ObserverNode {
 public:
  explicit ObserverNode(ObserverParams params) : params_(std::move(params)) {}
  void on_arm(const arm_state_t& m) { arm_ = m; }
  ObserverOutputs on_state(const aliengo_state_t& m) { return observer_step(params_, state_, {&m, arm_ ? &*arm_ : nullptr}); }
  // The ZIMP_EVENT that says a packet on `channel` was refused (not one intact message).
  event_t refused(const std::string& channel, std::size_t size);
  const ObserverParams& params() const { return params_; }

 private:
  ObserverParams params_;
  ObserverState state_;
  std::optional<arm_state_t> arm_;
};

}  // namespace zimp::controller

#include "zimp/checks/arm_identify.hpp"

#include <map>

#include "zimp/channels.hpp"
#include "zimp/checks/log_events.hpp"
#include "zimp/checks/scenario_params.hpp"
#include "zimp/common/error.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/config.hpp"
#include "zimp/safe_decode.hpp"

namespace zimp::checks {
namespace {

// The session's regime: its scenario's `scenario.regime` (sim/'s schema), if a config holds one.
std::string session_regime(const std::vector<ConfigFile>& configs) {
  for (const ConfigFile& c : configs) {
    try {
      const ConfigReader root(c.text, c.name);
      if (root.has("scenario") && root.child("scenario").has("regime")) return root.child("scenario").text("regime");
    } catch (const std::exception&) {
      // not YAML, or another kind of config
    }
  }
  return "";
}

}  // namespace

ArmIdentifyResult identify_arm_from_log(const ArmIdentifyOptions& o) {
  std::vector<ConfigFile> configs;
  std::string scenario;
  std::map<int64_t, arm_state_t> arms;  // by utime: paired with the ALIENGO_STATE of the same tick
  std::vector<aliengo_state_t> states;
  bool any_arm = false, any_truth = false;
  for_each_log_event(o.log_path, [&](const RawEvent& e) {
    if (e.channel == channel::kSession) {
      session_t s;
      if (safe_decode(e.data, static_cast<std::size_t>(e.size), s)) {
        scenario = s.scenario;
        for (const config_file_t& c : s.configs) configs.push_back({c.name, c.text});
      }
    } else if (e.channel == channel::kArmState) {
      arm_state_t a;
      if (safe_decode(e.data, static_cast<std::size_t>(e.size), a)) {
        arms[a.utime] = a;
        any_arm = true;
      }
    } else if (e.channel == channel::kSimTruth) {
      any_truth = true;
    } else if (e.channel == channel::kAliengoState) {
      aliengo_state_t s;
      if (safe_decode(e.data, static_cast<std::size_t>(e.size), s)) states.push_back(s);
    }
    return true;
  });
  if (states.empty()) throw InputError(o.log_path + ": channel ALIENGO_STATE: no messages");
  if (!any_arm) throw InputError(o.log_path + ": channel ARM_STATE: no messages (the arm's encoders)");

  ArmIdentifyResult r;
  const SessionParams sp = resolve_session_params(configs, scenario, std::nullopt, o.config_dir);
  r.arm = sp.arm;
  r.regime = session_regime(configs);
  if (sp.payload_kg > 0 && !r.regime.empty()) {
    r.configured_payload_kg = sp.payload_kg;
    try {
      r.configured_springs = make_arm_setup(r.arm, sp.payload_kg, parse_regime(r.regime, "ZIMP_SESSION", "scenario.regime")).springs;
    } catch (const std::exception&) {
      r.configured_springs.reset();  // no spring set for that payload: nothing to compare with
    }
  }

  std::vector<ArmSample> samples;
  const int64_t first = states.front().utime;
  for (const aliengo_state_t& s : states) {
    const double t = 1e-6 * static_cast<double>(s.utime - first);
    if (t < o.start_s) continue;
    const auto it = arms.find(s.utime);
    if (it == arms.end()) continue;
    const arm_state_t& a = it->second;
    ArmSample x{t, Vec3(a.q[0], a.q[1], a.q[2]), Vec3(a.dq[0], a.dq[1], a.dq[2]),
                Vec3(s.imu_accel[0], s.imu_accel[1], s.imu_accel[2]), Vec3(s.imu_gyro[0], s.imu_gyro[1], s.imu_gyro[2])};
    if (!x.q.allFinite() || !x.dq.allFinite() || !x.specific_force.allFinite() || !x.gyro.allFinite()) continue;
    samples.push_back(x);
  }
  r.samples = static_cast<long>(samples.size());
  r.rule = o.rule.value_or(any_truth ? StepRule::EulerStep : StepRule::HeldBase);
  r.identified = identify_arm(r.arm, samples, o.window_s, r.rule);
  return r;
}

}  // namespace zimp::checks

// zimp analyze identify LOG [--window S] [--start S] [--step-rule euler|held] [--write-arm FILE] [--json]
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "verbs_internal.hpp"
#include "zimp/checks/arm_identify.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"
#include "zimp/core/config.hpp"

namespace zimp::checks {
namespace {

struct IdentifyOptions {
  ArmIdentifyOptions log;
  std::string write_arm;
  bool json = false;
};

// The session's arm with one spring set: the identified stiffness, and the identified dampers
// under every regime name (the arm has one set of dampers; the regime a controller asks for
// picks it whatever it is), for payloads within half of the identified one either way. The
// identified rest is not written: a config's rests follow from its nominal pose and payload.
ArmParams identified_arm(const ArmParams& session_arm, const ArmIdentification& id) {
  ArmParams a = session_arm;
  ArmSpringSet set;
  set.payload_min = 0.5 * id.payload_kg;
  set.payload_max = 1.5 * id.payload_kg;
  set.stiffness = id.stiffness;
  set.damping_ud = set.damping_cd = set.damping_od = id.damping;
  a.spring_sets = {set};
  return a;
}

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

// 100 (identified - configured) / configured per joint; null where the configured value is 0.
nlohmann::json percent_json(const Vec3& identified, const Vec3& configured) {
  nlohmann::json out = nlohmann::json::array();
  for (int j = 0; j < 3; ++j) {
    if (configured[j] == 0.0) {
      out.push_back(nullptr);
    } else {
      out.push_back(100.0 * (identified[j] - configured[j]) / configured[j]);
    }
  }
  return out;
}

int run_identify(const IdentifyOptions& o) {
  const ArmIdentifyResult r = identify_arm_from_log(o.log);
  nlohmann::json doc = {{"log", o.log.log_path}, {"samples", r.samples}, {"window_s", o.log.window_s},
                        {"step_rule", r.rule == StepRule::EulerStep ? "euler" : "held"},
                        {"start_s", o.log.start_s}, {"regime", r.regime.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.regime)}};
  if (r.identified) {
    const ArmIdentification& id = *r.identified;
    doc["windows"] = id.windows;
    doc["identified"] = {{"stiffness", vec_json(id.stiffness)}, {"damping", vec_json(id.damping)},
                         {"rest", vec_json(id.rest)}, {"payload_kg", id.payload_kg}};
    doc["residual_rms"] = id.residual_rms;
    doc["momentum_rms"] = id.momentum_rms;
  } else {
    doc["identified"] = nullptr;
  }
  if (r.configured_springs && r.configured_payload_kg) {
    doc["configured"] = {{"stiffness", vec_json(r.configured_springs->stiffness)},
                         {"damping", vec_json(r.configured_springs->damping)},
                         {"rest", vec_json(r.configured_springs->rest)},
                         {"payload_kg", *r.configured_payload_kg}};
    if (r.identified) {
      doc["error_percent"] = {{"stiffness", percent_json(r.identified->stiffness, r.configured_springs->stiffness)},
                              {"damping", percent_json(r.identified->damping, r.configured_springs->damping)},
                              {"payload_kg", 100.0 * (r.identified->payload_kg - *r.configured_payload_kg) / *r.configured_payload_kg}};
    }
  } else {
    doc["configured"] = nullptr;
  }
  if (!o.write_arm.empty()) {
    if (!r.identified) throw InputError(o.log.log_path + ": nothing identified, so no arm config to write to " + o.write_arm);
    if (!(r.identified->payload_kg > 0) || !(r.identified->stiffness.minCoeff() > 0) || r.identified->damping.minCoeff() < 0) {
      throw InputError(o.log.log_path + ": the identified stiffness, damping or payload is not physical; no arm config written");
    }
    write_text_file(o.write_arm, "# Identified by zimp analyze identify from " + o.log.log_path + "\n" +
                                     arm_config_yaml(identified_arm(r.arm, *r.identified)));
    doc["arm_config"] = o.write_arm;
  }
  if (o.json) {
    print_json(doc);
  } else if (!r.identified) {
    std::cout << o.log.log_path << ": " << r.samples << " samples do not excite the arm enough to identify it "
              << "(a standing robot with a still arm; try a walking session)\n";
  } else {
    const ArmIdentification& id = *r.identified;
    std::cout << std::setprecision(4) << o.log.log_path << ": " << r.samples << " samples, " << id.windows << " windows of "
              << o.log.window_s << " s (" << (r.rule == StepRule::EulerStep ? "the simulator's Euler step" : "held base")
              << "); residual " << id.residual_rms << " of " << id.momentum_rms << " N m s\n";
    const auto line = [&](const char* name, const Vec3& v, const char* unit, const Vec3* configured) {
      std::cout << "  " << name << " " << v.x() << ", " << v.y() << ", " << v.z() << " " << unit;
      if (configured) std::cout << "  (configured " << configured->x() << ", " << configured->y() << ", " << configured->z() << ")";
      std::cout << "\n";
    };
    const ArmJointSprings* c = r.configured_springs ? &*r.configured_springs : nullptr;
    line("stiffness", id.stiffness, "N m/rad", c ? &c->stiffness : nullptr);
    line("damping  ", id.damping, "N m s/rad", c ? &c->damping : nullptr);
    line("rest     ", id.rest, "rad", c ? &c->rest : nullptr);
    std::cout << "  payload   " << id.payload_kg << " kg";
    if (r.configured_payload_kg) std::cout << "  (configured " << *r.configured_payload_kg << ")";
    std::cout << "\n";
    if (!o.write_arm.empty()) std::cout << "arm config: " << o.write_arm << "\n";
  }
  return r.identified ? kExitOk : kExitFailed;
}

}  // namespace

void register_analyze_identify(CLI::App& analyze, int& exit_code) {
  auto o = std::make_shared<IdentifyOptions>();
  o->log.config_dir = default_config_dir();
  CLI::App* sub = analyze.add_subcommand(
      "identify", "the arm's joint stiffness, damping and spring rest and the payload mass from a session's encoders and IMU "
                  "(least squares on the arm's momentum balance); exit 1 when the log does not excite the arm enough");
  sub->add_option("log", o->log.log_path, "session log (.lcmlog)")->required();
  sub->add_option("--window", o->log.window_s, "s per momentum-balance window (Hann-weighted, one every half window)")->check(CLI::PositiveNumber);
  sub->add_option("--start", o->log.start_s, "ignore the first S seconds")->check(CLI::NonNegativeNumber);
  sub->add_option("--step-rule", o->log.rule,
                  "how the samples were made: euler (the simulator's plant, one semi-implicit Euler step a sample) or held "
                  "(the robot: a continuous arm, the base under a command held over each tick); default: euler when the "
                  "log holds SIM_TRUTH")
      ->transform(CLI::CheckedTransformer(std::map<std::string, StepRule>{{"euler", StepRule::EulerStep}, {"held", StepRule::HeldBase}}));
  sub->add_option("--write-arm", o->write_arm,
                  "write the session's arm with the identified springs and dampers as an arm config "
                  "(a controller's static_arm.arm_config: the ARMPC predicts with them)");
  sub->add_flag("--json", o->json, "print one JSON document");
  sub->callback([o, &exit_code] { exit_code = run_identify(*o); });
}

}  // namespace zimp::checks

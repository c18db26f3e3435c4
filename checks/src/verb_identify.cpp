// zimp analyze identify LOG [--window S] [--start S] [--json]
#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "verbs_internal.hpp"
#include "zimp/checks/arm_identify.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/common/json.hpp"

namespace zimp::checks {
namespace {

struct IdentifyOptions {
  ArmIdentifyOptions log;
  bool json = false;
};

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
  if (o.json) {
    print_json(doc);
  } else if (!r.identified) {
    std::cout << o.log.log_path << ": " << r.samples << " samples do not excite the arm enough to identify it "
              << "(a standing robot with a still arm; try a walking session)\n";
  } else {
    const ArmIdentification& id = *r.identified;
    std::cout << std::setprecision(4) << o.log.log_path << ": " << r.samples << " samples, " << id.windows << " windows of "
              << o.log.window_s << " s; residual " << id.residual_rms << " of " << id.momentum_rms << " N m s\n";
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
  sub->add_option("--window", o->log.window_s, "s per momentum-balance window")->check(CLI::PositiveNumber);
  sub->add_option("--start", o->log.start_s, "ignore the first S seconds")->check(CLI::NonNegativeNumber);
  sub->add_flag("--json", o->json, "print one JSON document");
  sub->callback([o, &exit_code] { exit_code = run_identify(*o); });
}

}  // namespace zimp::checks

// The controller config: the stock file loads; a bad field is named.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "../core/test_configs.hpp"
#include "controller_fixtures.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/controller/node_config.hpp"
#include "zimp/core/config.hpp"

namespace zimp::controller {
namespace {

const std::string kMinimal = R"(controller:
  stand: {kp: [1, 1, 1], kd: [1, 1, 1], ramp_s: 1}
  safety: {stale_after_s: 0.02, aux_stale_after_s: 0.05, quaternion_tolerance: 0.001,
           damping_kd: [4, 4, 4], max_solver_failures: 5}
  walk: {autostart_after_s: -1, velocity: [0.1, 0, 0], max_acceleration: 0.1, start_delay_s: 0.5, velocity_trim_gain: 1, velocity_trim_limit: 0.15}
  swing: {kp: [1, 1, 1], kd: [1, 1, 1], foothold_velocity_gain: 0.05, foothold_lateral_offset: 0, touchdown_depth: 0, foothold_zmp_shift: 0.5, max_reach: 0.15, early_touchdown_phase: 0.5, late_touchdown_max_s: 0.1, late_reach_speed: 0.2}
  stance: {kp: [0, 0, 0], kd: [1, 1, 1]}
  mpc: {solver: structured, dt: 0.05, horizon: 20, update_every: 25, mass: 24.64, inertia: [0.2, 0.9, 0.9], com_offset: [0, 0, 0],
        mu: 0.5, fz_min: 5, fz_max: 250, zmp_margin: 0.04, zmp_backoff: 0.01, base_height: 0.35, max_position_lead: 0.1, max_yaw_lead: 0.1, sway_gain: 1, sway_lead_s: 0.3, sway_lead_turn_s: 0.3, max_sway_onto_segment: 0.25, sway_time_constant_s: 0.15, sway_centering: 0.5, sway_extra_inset: 0.01,
        weights: {rpy: [1, 1, 1], position: [1, 1, 1], angular_velocity: [1, 1, 1], linear_velocity: [1, 1, 1],
                  force: 1.0e-5, slack_linear: 1, slack_quadratic: 1}}
  wrench_source: static_arm
  static_arm: {arm_config: arm.yaml, payload: 2.0}
)";

TEST(ControllerConfig, StockFileLoads) {
  const ControllerParams p = test::stock_controller("gait_circular_crawl_df08.yaml");
  EXPECT_EQ(p.gait.type, GaitType::CircularCrawl);
  EXPECT_DOUBLE_EQ(p.gait.duty_factor, 0.8);
  EXPECT_DOUBLE_EQ(p.mpc.zmp_margin, 0.04);
  EXPECT_EQ(p.mpc.horizon, 20);
  EXPECT_EQ(p.wrench_source, WrenchSource::StaticArm);
  EXPECT_EQ(p.mpc.solver, MpcSolverKind::Structured);
  EXPECT_EQ(p.mpc.apply_after_ticks, 0);  // solved and applied in the tick that asks
  EXPECT_NEAR(p.robot.fall.max_tilt_rad, 40 * M_PI / 180, 1e-12);  // the robot config's fall, the controller's too
}

// What zimp live runs by default is the stock config with the MPC beside the ticks, nothing else:
// every line but its header comment and apply_after_ticks is controller.yaml's, so a change to
// one that is not made to the other fails here (and the live goldens, datasets/sessions_live,
// follow it: replay/README.md "Golden sessions").
TEST(ControllerConfig, TheLiveConfigIsTheStockOneBesideTheTicks) {
  const auto lines = [](const std::string& path) {
    std::vector<std::string> out;
    std::istringstream in(read_text_file(path));
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("#", 0) == 0) continue;  // the header comment
      out.push_back(line.find("apply_after_ticks:") != std::string::npos ? "apply_after_ticks" : line);
    }
    return out;
  };
  EXPECT_EQ(lines(test::stock_config("controller_live.yaml")), lines(test::stock_config("controller.yaml")));
  const ControllerParams live = load_controller_params(test::stock_config("controller_live.yaml"));
  EXPECT_EQ(live.mpc.apply_after_ticks, 2);
  EXPECT_EQ(load_controller_params(test::stock_config("controller.yaml")).mpc.apply_after_ticks, 0);
}

TEST(ControllerConfig, BadFieldIsNamed) {
  const RobotParams robot;
  const GaitParams gait;
  const ArmParams arm = test::stock_arm();
  EXPECT_NO_THROW(parse_controller_config(kMinimal, "c.yaml", robot, gait, arm));
  auto message = [&](const std::string& from, const std::string& to) {
    std::string text = kMinimal;
    text.replace(text.find(from), from.size(), to);
    try {
      parse_controller_config(text, "c.yaml", robot, gait, arm);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("horizon: 20", "horizon: 2.5"), "c.yaml: controller.mpc.horizon: must be a positive integer");
  EXPECT_EQ(message("wrench_source: static_arm", "wrench_source: sim_truth"),
            "c.yaml: controller.wrench_source: unknown source 'sim_truth' (expected none, static_arm or observer)");
  EXPECT_EQ(message("payload: 2.0", "payload: -1"), "c.yaml: controller.static_arm.payload: must be >= 0 (got -1)");
  EXPECT_NE(message("payload: 2.0}", "payload: 2.0, mass: 3}").find("controller.static_arm.mass: unknown key"), std::string::npos);
  EXPECT_EQ(message("fz_max: 250", "fz_max: 1"), "c.yaml: controller.mpc.fz_max: must be above fz_min");
  EXPECT_NE(message("mu: 0.5,", "").find("controller.mpc.mu: missing"), std::string::npos);
  EXPECT_EQ(message("solver: structured", "solver: qpoases"),
            "c.yaml: controller.mpc.solver: unknown solver 'qpoases' (expected structured or ipopt)");
  // A plan applied later than the next one is asked for would never be the one in use.
  EXPECT_EQ(message("update_every: 25,", "update_every: 25, apply_after_ticks: 25,"),
            "c.yaml: controller.mpc.apply_after_ticks: must be an integer from 0 to update_every - 1");
  EXPECT_EQ(message("update_every: 25,", "update_every: 25, apply_after_ticks: 1.5,"),
            "c.yaml: controller.mpc.apply_after_ticks: must be an integer from 0 to update_every - 1");
  EXPECT_EQ(message("update_every: 25,", "update_every: 25, apply_after_ticks: 24,"), "no error");
  // The optional sections: a mapping with known keys, or an error that names the field.
  EXPECT_EQ(message("late_reach_speed: 0.2}", "late_reach_speed: 0.2, foothold_edges: 0.04}"),
            "c.yaml: controller.swing.foothold_edges: expected a mapping, got '0.04'");
  EXPECT_NE(message("late_reach_speed: 0.2}", "late_reach_speed: 0.2, foothold_edges: {clearance: 0.04, step: 0.04, serch: 0.1}}")
                .find("controller.swing.foothold_edges.serch: unknown key, did you mean search?"),
            std::string::npos);
  EXPECT_EQ(message("late_reach_speed: 0.2}", "late_reach_speed: 0.2, foothold_edges: {clearance: 0.04, step: 0.04, search: 0.1}}"),
            "no error");
  EXPECT_EQ(message("update_every: 25,", "update_every: 25, zmp_row_margin_two_leg: -0.01,"),
            "c.yaml: controller.mpc.zmp_row_margin_two_leg: must be >= 0 (got -0.01)");
}

// The trunk and legs in the standing pose as one body: the values an independent sum of the
// 13 links of aliengo.yaml gives (parallel axes about the common CoM; computed by hand in Python).
TEST(ControllerConfig, InertiaAndComFromTheModel) {
  const RigidBodyModel m = rigid_body_from_model(test::stock_robot());
  EXPECT_NEAR(m.mass, 24.638, 1e-9);
  EXPECT_NEAR(m.com.x(), -0.0026, 1e-4);
  EXPECT_NEAR(m.com.y(), 0.0021, 1e-4);
  EXPECT_NEAR(m.com.z(), -0.0142, 1e-4);
  EXPECT_NEAR(m.inertia.x(), 0.2412, 1e-4);
  EXPECT_NEAR(m.inertia.y(), 0.8946, 1e-4);
  EXPECT_NEAR(m.inertia.z(), 0.9115, 1e-4);
  // The stock config asks for the model's values.
  const ControllerParams p = test::stock_controller();
  EXPECT_EQ(p.mpc.inertia, m.inertia);
  EXPECT_EQ(p.mpc.com_offset, m.com);
  // A vector still gives itself; other text is an error naming the key.
  const RobotParams robot = test::stock_robot();
  const GaitParams gait;
  const ArmParams arm = test::stock_arm();
  std::string text = kMinimal;
  EXPECT_EQ(parse_controller_config(text, "c.yaml", robot, gait, arm).mpc.inertia, Vec3(0.2, 0.9, 0.9));
  text.replace(text.find("inertia: [0.2, 0.9, 0.9]"), 24, "inertia: modle");
  EXPECT_THROW(parse_controller_config(text, "c.yaml", robot, gait, arm), ConfigError);
}

TEST(ControllerConfig, MissingReferencedFileIsAnInputError) {
  EXPECT_THROW(load_controller_params(test::stock_config("controller.yaml"), "/nonexistent/robot.yaml"), InputError);
}

}  // namespace
}  // namespace zimp::controller

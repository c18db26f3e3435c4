#include "zimp/sim/standing_pd.hpp"

#include "zimp/core/leg_kinematics.hpp"

namespace zimp::sim {

JointCommand standing_pd_command(const Plant& plant, StandingGains gains) {
  const RobotParams& robot = plant.config().robot;
  const PlantState rest = make_state(plant);
  const Vec3 com = base_orientation(plant, rest).inverse() * (system_com(rest) - base_position(plant, rest));
  const Vec3 q = robot.standing_joints;
  const double x_front = leg_foot_position(robot, Leg::FR, q).x(), x_hind = leg_foot_position(robot, Leg::RR, q).x();
  const double front_share = std::clamp((com.x() - x_hind) / (x_front - x_hind), 0.0, 1.0);
  const double weight = plant.total_mass() * kGravity;
  JointCommand c;
  for (int l = 0; l < kNumLegs; ++l) {
    const Leg leg = static_cast<Leg>(l);
    const bool front = leg == Leg::FR || leg == Leg::FL;
    const double fz = 0.5 * weight * (front ? front_share : 1.0 - front_share);
    const Vec3 tau = leg_stance_torque(robot, leg, q, Vec3(0, 0, fz));
    for (int j = 0; j < 3; ++j) {
      const std::size_t i = static_cast<std::size_t>(3 * l + j);
      c.q_des[i] = q[j];
      c.kp[i] = gains.kp;
      c.kd[i] = gains.kd;
      c.tau_ff[i] = tau[j];
    }
  }
  return c;
}

}  // namespace zimp::sim

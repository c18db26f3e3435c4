// The plant against core/'s models: geometry, standing with every payload, and the ZMP of
// core/zmp.hpp against the centre of pressure of MuJoCo's foot contacts (the sign conventions).
#include <gtest/gtest.h>

#include <iostream>
#include <utility>
#include <vector>

#include "sim_fixtures.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/leg_kinematics.hpp"
#include "zimp/core/whole_body.hpp"
#include "zimp/core/zmp.hpp"

namespace zimp::sim {
namespace {

using test::stock_plant_config;

TEST(PlantModel, GeometryMatchesCoreKinematics) {
  const Plant plant(stock_plant_config(2.5));
  const PlantState s = make_state(plant);
  const Vec3 base = base_position(plant, s);
  const ArmPose arm = arm_forward_kinematics(plant.config().arm, plant.config().arm_setup.q_nominal);
  EXPECT_LT((ee_position(plant, s) - (base + arm.end_effector)).norm(), 1e-9);
  for (int l = 0; l < kNumLegs; ++l) {
    const Vec3 foot = leg_foot_position(plant.config().robot, static_cast<Leg>(l), plant.config().robot.standing_joints);
    const Vec3 sim_foot(s.data->geom_xpos + 3 * plant.foot_geom[static_cast<std::size_t>(l)]);
    EXPECT_LT((sim_foot - (base + foot)).norm(), 1e-9) << kLegNames[static_cast<std::size_t>(l)];
  }
  // Feet start on the ground; robot + arm + payload mass as configured.
  EXPECT_NEAR(base.z(), -leg_foot_position(plant.config().robot, Leg::FR, plant.config().robot.standing_joints).z() +
                            plant.config().robot.foot_radius, 1e-12);
  EXPECT_NEAR(plant.total_mass(), plant.config().robot.total_mass() + plant.config().arm.mass() + 2.5, 1e-9);
}

TEST(PlantModel, WholeBodyCoMMatchesCore) {
  const Plant plant(stock_plant_config(5.0));
  const PlantState s = make_state(plant);
  LegJoints q;
  const LegVector legs = leg_positions(plant, s);
  for (int i = 0; i < 12; ++i) q[i] = legs[static_cast<std::size_t>(i)];
  const MassPoint com = whole_body_com(plant.config().robot, plant.config().arm, 5.0,
                                       {base_position(plant, s), base_orientation(plant, s)}, q, arm_positions(plant, s));
  EXPECT_NEAR(com.mass, plant.total_mass(), 1e-9);
  EXPECT_LT((com.com - system_com(s)).norm(), 1e-9);
}

// core's arm model (the ARMPC's and the observer's) against MuJoCo's for both arm forms: this
// project's rods and the lab's links written out (link 0 with mass, link 1's inertia turned
// 45 degrees, the payload off the end-effector). Base welded, arm away from its nominal pose.
TEST(PlantModel, ArmMassMatrixAndGravityAreMuJoCosForBothArms) {
  for (const auto& [name, arm] : {std::pair{"arm_rods.yaml", test::rod_arm()}, std::pair{"arm.yaml", test::stock_arm()}}) {
    PlantConfig c = make_plant_config(test::stock_robot(), arm, 2.5, ArmRegime::CD);
    c.fixed_base = true;
    const Plant plant(c);
    PlantState st = make_state(plant);
    const Vec3 q = c.arm_setup.q_nominal + Vec3(0.2, -0.15, 0.25);
    for (std::size_t j = 0; j < 3; ++j) {
      st.data->qpos[plant.arm_qpos[j]] = q[static_cast<int>(j)];
      st.data->qvel[plant.arm_dof[j]] = 0.0;
    }
    mj_forward(&plant.model(), st.data.get());
    std::vector<mjtNum> full(static_cast<std::size_t>(plant.model().nv * plant.model().nv));
    mj_fullM(&plant.model(), full.data(), st.data->qM);
    Mat3 mujoco_mass;
    Vec3 mujoco_gravity;
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        mujoco_mass(static_cast<int>(i), static_cast<int>(j)) = full[static_cast<std::size_t>(plant.arm_dof[i] * plant.model().nv + plant.arm_dof[j])];
      }
      mujoco_gravity[static_cast<int>(i)] = -st.data->qfrc_bias[plant.arm_dof[i]];  // at rest the bias is gravity's
    }
    // 1e-7: the plant's payload body has a rotational inertia of 1e-8 that core's point mass has not.
    EXPECT_LT((arm_mass_matrix(arm, 2.5, q) - mujoco_mass).norm(), 1e-7) << name;
    EXPECT_GT(mujoco_mass.norm(), 0.1) << name;
    EXPECT_LT((arm_gravity_torque(arm, 2.5, q) - mujoco_gravity).norm(), 1e-9 * mujoco_gravity.norm()) << name;
    const Vec3 base = base_position(plant, st);
    EXPECT_LT((ee_position(plant, st) - (base + arm_forward_kinematics(arm, q).end_effector)).norm(), 1e-9) << name;
  }
}

// core's leg dynamics (the swing legs' feed-forward, controller/README.md "Swing legs' weight and
// inertia") against MuJoCo's: each leg's block of the mass matrix, rotors included, and its bias
// force (C qd and gravity) with the joints moving. Base welded, legs away from the standing pose.
TEST(PlantModel, LegMassMatrixAndBiasForceAreMuJoCos) {
  PlantConfig c = make_plant_config(test::stock_robot(), test::stock_arm(), 2.5, ArmRegime::CD);
  c.fixed_base = true;
  const Plant plant(c);
  PlantState st = make_state(plant);
  const Vec3 q(0.15, 0.75, -1.45), qd(1.1, -2.3, 3.7);
  for (std::size_t k = 0; k < kNumLegJoints; ++k) {
    st.data->qpos[plant.leg_qpos[k]] = q[static_cast<int>(k % 3)];
    st.data->qvel[plant.leg_dof[k]] = qd[static_cast<int>(k % 3)];
  }
  mj_forward(&plant.model(), st.data.get());
  const int nv = plant.model().nv;
  std::vector<mjtNum> full(static_cast<std::size_t>(nv * nv));
  mj_fullM(&plant.model(), full.data(), st.data->qM);
  const Vec3 gravity_base = base_orientation(plant, st).toRotationMatrix().transpose() * Vec3(0, 0, -kGravity);
  for (int i = 0; i < kNumLegs; ++i) {
    const Leg leg = static_cast<Leg>(i);
    Mat3 mujoco_mass;
    Vec3 mujoco_bias;
    for (int a = 0; a < 3; ++a) {
      const int da = plant.leg_dof[static_cast<std::size_t>(3 * i + a)];
      for (int b = 0; b < 3; ++b) mujoco_mass(a, b) = full[static_cast<std::size_t>(da * nv + plant.leg_dof[static_cast<std::size_t>(3 * i + b)])];
      mujoco_bias[a] = st.data->qfrc_bias[da];
    }
    const Mat3 core_mass = leg_mass_matrix(c.robot, leg, q);
    EXPECT_LT((core_mass - mujoco_mass).norm(), 1e-9 * mujoco_mass.norm()) << i;
    // MuJoCo's bias is C qd minus the generalised gravity force.
    const Vec3 core_bias = leg_inertial_torque(c.robot, leg, q, qd, Vec3::Zero()) - leg_gravity_torque(c.robot, leg, q, gravity_base);
    EXPECT_LT((core_bias - mujoco_bias).norm(), 1e-6 * mujoco_bias.norm()) << i << ": " << core_bias.transpose() << " vs " << mujoco_bias.transpose();
  }
}

TEST(PlantModel, SpringsComeFromTheArmSetup) {
  const Plant plant(stock_plant_config(5.0, ArmRegime::UD));
  const ArmSetup& setup = plant.config().arm_setup;
  const mjModel& m = plant.model();
  for (std::size_t j = 0; j < 3; ++j) {
    const int dof = plant.arm_dof[j];
    const int jnt = m.dof_jntid[dof];
    EXPECT_DOUBLE_EQ(m.jnt_stiffness[jnt], setup.springs.stiffness[static_cast<int>(j)]);
    EXPECT_DOUBLE_EQ(m.dof_damping[dof], setup.springs.damping[static_cast<int>(j)]);
    EXPECT_DOUBLE_EQ(m.qpos_spring[plant.arm_qpos[j]], setup.springs.rest[static_cast<int>(j)]);
  }
}

TEST(PlantModel, MotorTorquesAreClampedToTheLimits) {
  const Plant plant(stock_plant_config(0.0));
  JointCommand c;
  c.tau_ff.fill(1000.0);
  c.tau_ff[2] = -1000.0;
  const LegVector tau = low_level_torque(plant, c, LegVector{}, LegVector{});
  EXPECT_DOUBLE_EQ(tau[0], 35.278);
  EXPECT_DOUBLE_EQ(tau[2], -44.4);
  c = limp_command();
  c.kp[4] = 10.0;
  c.q_des[4] = 0.5;
  EXPECT_DOUBLE_EQ(low_level_torque(plant, c, LegVector{}, LegVector{})[4], 5.0);
}

class Standing : public ::testing::TestWithParam<double> {};

// Paper set-up: the robot stands 30 s under a standing PD; the loaded arm settles at its
// nominal configuration, the end-effector where the arm config carries it.
TEST_P(Standing, ThirtySecondsWithTheLoadAtItsNominalPosition) {
  const double payload = GetParam();
  const Plant plant(stock_plant_config(payload));
  PlantState s = make_state(plant);
  bool fell = false;
  const JointCommand cmd = standing_pd_command(plant);
  for (int k = 0; k < static_cast<int>(30.0 / plant.tick_seconds()); ++k) {
    step_tick(plant, s, cmd, Vec3::Zero());
    fell = fell || has_fallen(plant, s);
  }
  EXPECT_FALSE(fell);
  EXPECT_NEAR(s.time(), 30.0, 1e-6);
  const FootContacts feet = foot_contacts(plant, s);
  for (bool t : feet.touching) EXPECT_TRUE(t);
  const Vec3 ee_in_base = base_orientation(plant, s).conjugate() * (ee_position(plant, s) - base_position(plant, s));
  EXPECT_LT((ee_in_base - plant.config().arm.nominal_ee).norm(), 0.03) << payload << " kg";
  EXPECT_LT((arm_positions(plant, s) - plant.config().arm_setup.q_nominal).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LT(arm_velocities(plant, s).norm(), 1e-3);  // settled
  const Vec3 up = base_orientation(plant, s) * Vec3::UnitZ();
  EXPECT_GT(up.z(), std::cos(5.0 * M_PI / 180.0));
}

INSTANTIATE_TEST_SUITE_P(Payloads, Standing, ::testing::Values(0.0, 2.5, 5.0, 8.0));

// ZMP of the whole system (robot + arm + payload; f_ext = the disturbance only) from the CoM
// motion, against the centre of pressure of the contact forces. Quasi-static: the ZMP formula
// neglects the change of angular momentum, so it is compared once the arm has settled.
Vec2 zmp_of(const Plant& plant, const PlantState& s) {
  ZmpInput in;
  in.mass = plant.total_mass();
  in.com = system_com(s);
  in.com_acc = s.com_acceleration;
  in.external = {s.ee_force, ee_position(plant, s)};
  return zmp_planar(in, 0.0);
}

TEST(ZmpAgainstContacts, StandingAndUnderSteadyPushes) {
  const Plant plant(stock_plant_config(2.5));
  PlantState s = make_state(plant);
  test::stand(plant, s, 2.0, [](double) { return Vec3::Zero(); });
  const Vec2 cop_rest = centre_of_pressure(foot_contacts(plant, s));
  EXPECT_LT((zmp_of(plant, s) - cop_rest).norm(), 0.005);

  // A push ramped in over 1 s and held: forward along world x, then left along y.
  for (const Vec3& push : {Vec3(20, 0, 0), Vec3(-20, 0, 0), Vec3(0, 20, 0)}) {
    PlantState p = make_state(plant);
    test::stand(plant, p, 4.0, [&](double t) { return Vec3(std::min(t / 1.0, 1.0) * push); });
    const Vec2 cop = centre_of_pressure(foot_contacts(plant, p));
    const Vec2 zmp = zmp_of(plant, p);
    EXPECT_LT((zmp - cop).norm(), 0.005) << "push " << push.transpose() << ": zmp " << zmp.transpose() << " cop "
                                         << cop.transpose();
    // The push must move the centre of pressure, or the comparison proves nothing: a force
    // along +x at the end-effector (above the ground) moves it forward, f h / (m g).
    const Vec2 shift = cop - cop_rest;
    const double expected = push.norm() * ee_position(plant, p).z() / (plant.total_mass() * kGravity);
    EXPECT_GT(shift.dot(push.head<2>().normalized()), 0.5 * expected) << push.transpose();
  }
}

// During an impulse the robot is not quasi-static: the ZMP from the CoM motion alone misses the
// change of angular momentum. With it (moment balance about the CoM: the ZMP moves by
// (-Ldot_y, Ldot_x) / F_z, F_z the ground's normal force) it matches the contact CoP.
TEST(ZmpAgainstContacts, DuringAnImpulseWithTheAngularMomentumRate) {
  const Plant plant(stock_plant_config(2.5));
  PlantState s = make_state(plant);
  test::stand(plant, s, 2.0, [](double) { return Vec3::Zero(); });
  const JointCommand cmd = standing_pd_command(plant);
  double worst_full = 0.0, worst_com_only = 0.0;
  for (int k = 0; k < 100; ++k) {  // 0.2 s of 30 N along x, as the paper's pulses
    step_tick(plant, s, cmd, Vec3(30, 0, 0));
    if (k < 5) continue;  // the finite differences lag the force's step by a tick or two
    const Vec2 cop = centre_of_pressure(foot_contacts(plant, s));
    const Vec2 com_only = zmp_of(plant, s);
    const double fz = plant.total_mass() * (kGravity + s.com_acceleration.z()) - s.ee_force.z();
    const Vec2 full = com_only + Vec2(-s.angular_momentum_rate.y(), s.angular_momentum_rate.x()) / fz;
    worst_full = std::max(worst_full, (full - cop).norm());
    worst_com_only = std::max(worst_com_only, (com_only - cop).norm());
  }
  EXPECT_LT(worst_full, 0.005);
  RecordProperty("worst_full_mm", std::to_string(1000 * worst_full));
  RecordProperty("worst_com_only_mm", std::to_string(1000 * worst_com_only));
  std::cout << "impulse: ZMP with Ldot within " << 1000 * worst_full << " mm of the CoP, without " << 1000 * worst_com_only
            << " mm\n";
}

TEST(ZmpAgainstContacts, ContactForcesCarryTheWeight) {
  const Plant plant(stock_plant_config(8.0));
  PlantState s = make_state(plant);
  test::stand(plant, s, 3.0, [](double) { return Vec3::Zero(); });
  const FootContacts feet = foot_contacts(plant, s);
  Vec3 total = Vec3::Zero();
  for (const Vec3& f : feet.force) total += f;
  EXPECT_NEAR(total.z(), plant.total_mass() * kGravity, 0.01 * plant.total_mass() * kGravity);
  EXPECT_LT(total.head<2>().norm(), 1.0);
  // At rest the arm pushes down on the trunk with its own and the payload's weight, and pitches
  // it nose down (weights ahead of the mount: a positive moment about +y).
  const Wrench arm = arm_mount_wrench(plant, s);
  EXPECT_NEAR(arm.force.z(), -(plant.config().arm.mass() + 8.0) * kGravity, 0.05);
  EXPECT_GT(arm.torque.y(), 0.0);
  // The payload sits in front: the front feet carry more than the hind feet.
  EXPECT_GT(feet.force[0].z() + feet.force[1].z(), feet.force[2].z() + feet.force[3].z());
}

}  // namespace
}  // namespace zimp::sim

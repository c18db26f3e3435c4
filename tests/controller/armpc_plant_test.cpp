// The ARMPC's arm on a moving base (armpc_model.hpp) against MuJoCo's rigid-body dynamics of the
// plant: the trunk given an acceleration (linear, angular, and a tilt), the legs held still, the
// arm's joint accelerations from MuJoCo's mass matrix, bias and passive forces, against the
// model's, with the model's base accelerations set to the same values through the ground forces.
// The fixed-base parts (mass matrix, gravity) are PlantModel.ArmMassMatrixAndGravityAreMuJoCos;
// this tests the coupling blocks of the paper's equation.
#include <gtest/gtest.h>

#include <vector>

#include "../core/test_configs.hpp"
#include "controller_fixtures.hpp"
#include "zimp/controller/armpc_model.hpp"
#include "zimp/core/arm_modes.hpp"
#include "zimp/sim/plant.hpp"

namespace zimp::controller {
namespace {

struct BaseMotion {
  const char* name;
  Vec3 rpy;                 // base orientation (roll, pitch about the yawed axes; yaw)
  Vec3 com_acceleration;    // world, of the model's CoM point (mpc.com_offset on the trunk)
  Vec3 angular_acceleration;  // world
  double tolerance;         // on q'', rad/s^2
};

class ArmOnAMovingBase : public ::testing::Test {
 protected:
  static constexpr double kPayload = 2.0;
  ControllerParams p = load_controller_params(test::stock_config("controller_armpc.yaml"), "", "", kPayload, "cd");
  sim::Plant plant{sim::make_plant_config(test::stock_robot(), test::stock_arm(), kPayload, ArmRegime::CD)};

  // MuJoCo: the arm's q'' with the trunk's free joint accelerated as `motion` says, the legs'
  // accelerations zero, everything at rest (no velocity products).
  Vec3 mujoco_arm_acceleration(const BaseMotion& motion, const Vec3& q) const {
    const mjModel& m = plant.model();
    sim::PlantState st = sim::make_state(plant);
    mjData* d = st.data.get();
    const Quat orientation = Eigen::AngleAxisd(motion.rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(motion.rpy.y(), Vec3::UnitY()) *
                             Eigen::AngleAxisd(motion.rpy.x(), Vec3::UnitX());
    const int root = plant.root_qpos;
    d->qpos[root + 3] = orientation.w();
    d->qpos[root + 4] = orientation.x();
    d->qpos[root + 5] = orientation.y();
    d->qpos[root + 6] = orientation.z();
    for (std::size_t j = 0; j < 3; ++j) d->qpos[plant.arm_qpos[j]] = q[static_cast<int>(j)];
    for (int i = 0; i < m.nv; ++i) d->qvel[i] = 0.0;
    mj_forward(&m, d);

    const int nv = m.nv;
    std::vector<mjtNum> full(static_cast<std::size_t>(nv * nv));
    mj_fullM(&m, full.data(), d->qM);
    const auto mass = [&](int i, int j) { return full[static_cast<std::size_t>(i * nv + j)]; };
    // The free joint: its origin's linear acceleration (world) and the angular one in the trunk's
    // frame. At rest the origin's is the CoM point's less alpha x (R c).
    const Mat3 r = orientation.toRotationMatrix();
    const Vec3 origin_acceleration = motion.com_acceleration - motion.angular_acceleration.cross(r * p.mpc.com_offset);
    std::vector<double> qacc(static_cast<std::size_t>(nv), 0.0);
    const int root_dof = m.jnt_dofadr[m.body_jntadr[plant.trunk_body]];
    const Vec3 local_angular = r.transpose() * motion.angular_acceleration;
    for (int i = 0; i < 3; ++i) {
      qacc[static_cast<std::size_t>(root_dof + i)] = origin_acceleration[i];
      qacc[static_cast<std::size_t>(root_dof + 3 + i)] = local_angular[i];
    }
    Mat3 arm_mass;
    Vec3 rhs;
    for (std::size_t i = 0; i < 3; ++i) {
      const int a = plant.arm_dof[i];
      rhs[static_cast<int>(i)] = d->qfrc_passive[a] - d->qfrc_bias[a];
      for (int j = 0; j < nv; ++j) rhs[static_cast<int>(i)] -= mass(a, j) * qacc[static_cast<std::size_t>(j)];
      for (std::size_t k = 0; k < 3; ++k) arm_mass(static_cast<int>(i), static_cast<int>(k)) = mass(a, plant.arm_dof[k]);
    }
    return arm_mass.ldlt().solve(rhs);
  }

  // The model: ground forces chosen so that its base accelerations are `motion`'s, then its q''.
  Vec3 model_arm_acceleration(const BaseMotion& motion, const Vec3& q) const {
    SrbdStage st;
    st.feet = {Vec3(0.24, -0.134, 0), Vec3(0.24, 0.134, 0), Vec3(-0.24, -0.134, 0), Vec3(-0.24, 0.134, 0)};
    st.reference.rpy = Vec3(0, 0, motion.rpy.z());
    st.com_linearisation = Vec3(0, 0, 0.35);
    const ContinuousModel c = armpc_continuous_model(p.mpc, p.armpc, st, q, Vec3::Zero());
    Eigen::VectorXd x = Eigen::VectorXd::Zero(kArmpcStates);
    x.segment<3>(0) = st.com_linearisation;
    x.segment<3>(3) = motion.rpy;
    x.segment<3>(12) = q;
    const Eigen::VectorXd free = c.a * x + c.c;  // the accelerations without forces
    Eigen::Matrix<double, 6, 1> wanted;
    wanted << motion.com_acceleration, motion.angular_acceleration;
    const Eigen::MatrixXd b_base = c.b.middleRows(6, 6);  // v' and w' rows
    const Eigen::VectorXd u = b_base.completeOrthogonalDecomposition().solve(wanted - free.segment<6>(6));
    const Eigen::VectorXd acc = free + c.b * u;
    EXPECT_LT((acc.segment<6>(6) - wanted).norm(), 1e-9 * (1.0 + wanted.norm())) << motion.name;
    return acc.segment<3>(15);
  }
};

TEST_F(ArmOnAMovingBase, JointAccelerationsAreMuJoCos) {
  ASSERT_EQ(p.mpc.model, MpcModel::Armpc);
  const Vec3 q = p.armpc.rest_pose + Vec3(0.15, -0.1, 0.2);
  // Exact (the model is linearised at these joints and at rest) but for the tilt, linear in the
  // model: the gravity's part along the tilted axis, g (1 - cos delta), is left out (0.01 rad/s^2
  // on the pitch joint at 0.02 rad). Exact is 1e-6 rad/s^2: the plant's payload body has a
  // rotational inertia of 1e-8 kg m^2 that the model's point mass has not (5e-7 rad/s^2).
  constexpr double kExact = 1e-6;
  const std::vector<BaseMotion> motions = {
      {"at rest", Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), kExact},
      {"lateral 1 m/s2", Vec3::Zero(), Vec3(0, 1, 0), Vec3::Zero(), kExact},
      {"forward 1 m/s2", Vec3::Zero(), Vec3(1, 0, 0), Vec3::Zero(), kExact},
      {"up 1 m/s2", Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), kExact},
      {"yaw 2 rad/s2", Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, 2), kExact},
      {"roll 2 rad/s2", Vec3::Zero(), Vec3::Zero(), Vec3(2, 0, 0), kExact},
      {"pitch 2 rad/s2", Vec3::Zero(), Vec3::Zero(), Vec3(0, 2, 0), kExact},
      {"yawed 0.6, lateral and yaw", Vec3(0, 0, 0.6), Vec3(0, 1, 0), Vec3(0, 0, 1), kExact},
      {"rolled 0.02", Vec3(0.02, 0, 0), Vec3::Zero(), Vec3::Zero(), 0.015},
      {"pitched 0.02", Vec3(0, 0.02, 0), Vec3::Zero(), Vec3::Zero(), 0.015},
  };
  const Vec3 at_rest = mujoco_arm_acceleration(motions.front(), q);
  for (const BaseMotion& motion : motions) {
    const Vec3 mujoco = mujoco_arm_acceleration(motion, q);
    const Vec3 model = model_arm_acceleration(motion, q);
    std::cout << motion.name << ": MuJoCo's q'' less at rest " << (mujoco - at_rest).transpose() << ", the model's less MuJoCo's "
              << (model - mujoco).transpose() << "\n";
    EXPECT_LT((model - mujoco).cwiseAbs().maxCoeff(), motion.tolerance) << motion.name;
  }
}

}  // namespace
}  // namespace zimp::controller

#include "mpc_capture.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "../core/test_configs.hpp"
#include "zimp/controller/solvers.hpp"
#include "zimp/core/arm_model.hpp"
#include "zimp/core/arm_modes.hpp"

namespace zimp::test {

std::vector<CapturedProblem> capture_walk(const controller::ControllerParams& params, WalkRun run) {
  const std::unique_ptr<controller::MpcSolver> solver = controller::make_mpc_solver(params.mpc);
  RecordingSolver recording(*solver);
  run.solver = &recording;
  run_walk(params, run);
  return std::move(recording.seen);
}

std::vector<WalkRun> benchmark_walks(double walk_s) {
  sim::Disturbance impulse;  // Table I: 8 pulses of 30 N for 0.2 s along world x
  impulse.type = sim::DisturbanceType::ImpulseTrain;
  impulse.start = 2.0;
  impulse.amplitude = 30.0;
  sim::Disturbance sinusoid;  // Table I: 20 N at 1 Hz along world x
  sinusoid.type = sim::DisturbanceType::Sinusoid;
  sinusoid.start = 1.0;
  sinusoid.amplitude = 20.0;
  sinusoid.duration = 1e3;
  std::vector<WalkRun> walks;
  for (const char* gait : {"gait_back_diagonal_crawl_df08.yaml", "gait_circular_crawl_df08.yaml"}) {
    for (double payload : {2.0, 5.0}) {
      WalkRun r;
      r.gait_file = gait;
      r.payload_kg = payload;
      r.duration_s = walk_s;
      r.disturbances = {payload < 3 ? impulse : sinusoid};
      walks.push_back(r);
    }
  }
  return walks;
}

controller::MpcProblem armpc_shaped(const controller::MpcProblem& srbd, double payload_kg, double dt) {
  constexpr int kBase = 12, kArm = 6, kNx = kBase + kArm;
  const ArmParams arm = stock_arm();
  const ArmSetup setup = make_arm_setup(arm, payload_kg, ArmRegime::CD);
  const Vec3& q = setup.q_nominal;
  const Mat3 mass = arm_mass_matrix(arm, payload_kg, q);
  const Mat3 stiffness = Mat3(setup.springs.stiffness.asDiagonal()) - arm_gravity_torque_gradient(arm, payload_kg, q);
  const Mat3 damping = setup.springs.damping.asDiagonal();
  const Mat3 jac = arm_ee_jacobian(arm, q);
  const Mat3 m_inv = mass.inverse();
  const double base_mass = 24.64;
  const int nu = srbd.nu();

  controller::MpcProblem p;
  p.x0 = Eigen::VectorXd::Zero(kNx);
  p.x0.head(kBase) = srbd.x0;
  p.x0.segment<3>(kBase) = Vec3(0.02, -0.03, 0.01);  // the arm a little off its rest
  for (const controller::MpcStage& s : srbd.stages) {
    // The SRBD's continuous model back from its exact discretisation (A_c^2 = 0).
    const Eigen::MatrixXd ac_base = (s.a - Eigen::MatrixXd::Identity(kBase, kBase)) / dt;
    const Eigen::MatrixXd undo = Eigen::MatrixXd::Identity(kBase, kBase) - ac_base * (dt / 2);
    const Eigen::MatrixXd bc_base = undo * s.b / dt;
    const Eigen::VectorXd cc_base = undo * s.c / dt;

    // [x' ; 1]' = M [x ; u ; 1]: continuous base, arm, and their coupling.
    Eigen::MatrixXd big = Eigen::MatrixXd::Zero(kNx + nu + 1, kNx + nu + 1);
    auto ac = big.block(0, 0, kNx, kNx);
    auto bc = big.block(0, kNx, kNx, nu);
    auto cc = big.block(0, kNx + nu, kNx, 1);
    ac.topLeftCorner(kBase, kBase) = ac_base;
    bc.topRows(kBase) = bc_base;
    cc.topRows(kBase) = cc_base;
    ac.block<3, 3>(kBase, kBase + 3) = Mat3::Identity();
    ac.block<3, 3>(kBase + 3, kBase) = -m_inv * stiffness;
    ac.block<3, 3>(kBase + 3, kBase + 3) = -m_inv * damping;
    // The base's acceleration drives the arm through the payload's inertia...
    bc.bottomRows(3) = -m_inv * jac.transpose() * payload_kg * bc_base.middleRows(6, 3);
    // ...and the arm's own acceleration pushes the base back.
    ac.block(6, kBase, 3, kArm) = -(payload_kg / base_mass) * jac * ac.block(kBase + 3, kBase, 3, kArm);
    const Eigen::MatrixXd phi = (big * dt).exp();

    controller::MpcStage a = s;
    a.a = phi.topLeftCorner(kNx, kNx);
    a.b = phi.block(0, kNx, kNx, nu);
    a.c = phi.block(0, kNx + nu, kNx, 1);
    a.q_diag = Eigen::VectorXd(kNx);
    a.q_diag << s.q_diag, 5, 5, 5, 10, 10, 10;
    a.x_ref = Eigen::VectorXd::Zero(kNx);
    a.x_ref.head(kBase) = s.x_ref;
    for (controller::LinearRows* rows : {&a.hard, &a.soft}) {
      Eigen::MatrixXd cx = Eigen::MatrixXd::Zero(rows->rows(), kNx);
      cx.leftCols(kBase) = rows->cx;
      rows->cx = cx;
    }
    // The load's horizontal shift moves the ZMP by its mass share; the rows' edge directions
    // are not in the problem, so each row takes the sagittal or the lateral shift in turn.
    for (int r = 0; r < a.soft.rows(); ++r) {
      a.soft.cx.block(r, kBase, 1, 3) = (payload_kg / base_mass) * jac.row(r % 2) * (r % 4 < 2 ? 1.0 : -1.0);
    }
    p.stages.push_back(std::move(a));
  }
  return p;
}

}  // namespace zimp::test

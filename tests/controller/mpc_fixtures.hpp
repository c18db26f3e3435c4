#pragma once
// An MPC parameter set for the solver and row tests, spelled out here (MpcParams has no values
// of its own; the stock controller.yaml is the walking controller's, tuned apart from these).

#include "zimp/controller/controller_params.hpp"

namespace zimp::test {

inline controller::MpcParams reference_mpc_params() {
  controller::MpcParams m;
  m.dt = 0.05;
  m.horizon = 20;
  m.update_every = 25;
  m.mass = 24.64;
  m.inertia = Vec3(0.2, 0.9, 0.9);
  m.com_offset = Vec3(0.008, 0.004, 0.0);
  m.mu = 0.6;
  m.fz_min = 5.0;
  m.fz_max = 250.0;
  m.zmp_margin = 0.04;
  m.base_height = 0.35;
  m.w_rpy = Vec3(200, 200, 50);
  m.w_pos = Vec3(20, 20, 500);
  m.w_omega = Vec3(1, 1, 1);
  m.w_vel = Vec3(10, 10, 10);
  m.w_force = 1e-5;
  m.slack_linear = 1e3;
  m.slack_quadratic = 1e5;
  m.max_position_lead = 0.1;
  m.sway_gain = 1.0;
  m.sway_time_constant_s = 0.15;
  m.sway_lead_s = 0.3;
  m.max_sway_onto_segment = 0.25;
  m.sway_centering = 0.5;
  m.sway_extra_inset = 0.01;
  return m;
}

}  // namespace zimp::test

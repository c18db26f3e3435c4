#pragma once
// Footholds and swing-foot trajectories (world frame, foot centres).

#include "zimp/controller/controller_params.hpp"
#include "zimp/controller/terrain_map.hpp"

namespace zimp::controller {

// Nominal stance foot under the hip: the standing pose's foot position in the base frame, moved
// outward by the configured lateral offset.
Vec3 nominal_foot_base(const ControllerParams& p, Leg leg);

// Raibert-style foothold for a touchdown with the base at `base_xy_at_touchdown` and heading `yaw`:
// nominal foot + v_des T_stance / 2 + k (v - v_des), on the ground (+ foot radius): the terrain
// map's height there when there is a map covering it, else `ground_z`. Velocities are world xy.
Vec3 plan_foothold(const ControllerParams& p, Leg leg, const Vec3& base_at_touchdown, double yaw, const Vec2& v_des,
                   const Vec2& v_measured, double ground_z, const TerrainMap* terrain = nullptr);

// The foothold moved horizontally to within `reach` of `hip_xy` (unchanged when it is already).
// A foothold beyond the leg's reach from where the body will really be is not reached: the leg
// stretches, the inverse kinematics gives up and the foot lands late and far.
Vec3 clamp_to_reach(const Vec3& foothold, const Vec2& hip_xy, double reach);

struct SwingPoint {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
};

// From lift-off to foothold over `duration` s: smooth (zero end-velocity) horizontal motion and a
// vertical bump of height `apex` above the straight line; the last `touchdown_depth` m below the
// foothold make a firm contact. phase in [0, 1].
SwingPoint swing_point(const Vec3& liftoff, const Vec3& foothold, double apex, double touchdown_depth, double phase,
                       double duration);

// |det J| of a leg's foot Jacobian below which the leg is taken as stretched: no joint velocity
// or acceleration is derived from the foot's.
inline constexpr double kSingularFootJacobian = 1e-6;

// The joint acceleration that gives one leg's foot the acceleration `foot_acceleration` (base
// frame) at joints q moving at qd: J^-1 (a - Jdot qd), Jdot qd by a central difference of J along
// qd. Zero where J is singular.
Vec3 joint_acceleration_for_foot(const RobotParams& robot, Leg leg, const Vec3& q, const Vec3& qd, const Vec3& foot_acceleration);

}  // namespace zimp::controller

#pragma once
// The invariants of one session, computed as a streaming consumer of decoded messages: feed each
// message in log order with consume(), then call finish(). No I/O here; the log adapter
// (log_check.hpp) is a thin layer over it, and tests feed hand-built message sequences.
//
// The system whose ZMP is taken is always robot + arm + payload together (see checks/README.md):
//  - with SIM_TRUTH: its total_mass, com_position, com_acceleration, and f_ext = ee_force (the
//    true disturbance) at ee_position;
//  - without it (hardware): the whole-body CoM from kinematics (base pose, leg and arm joints),
//    the CoM acceleration approximated by the trunk's from the IMU, f_ext = the observer's
//    ZIMP_WRENCH force at its point (zero when there is none).
// The support polygon comes from ALIENGO_STATE's contact flags and the feet's forward kinematics.

#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "zimp/channels.hpp"
#include "zimp/checks/thresholds.hpp"
#include "zimp/checks/verdict.hpp"
#include "zimp/core/params.hpp"

namespace zimp::checks {

struct CheckParams {
  RobotParams robot;
  ArmParams arm;
  double payload_kg = 0.0;  // for the kinematic CoM (hardware logs)
  Thresholds thresholds;
  bool record_series = false;  // keep per-tick samples for the report and campaign figures
};

// Per-tick samples kept when record_series is set (times from the first state, s).
struct TickSample {
  double t = 0.0;
  double margin = 0.0;  // NaN when there is no support
  Vec2 zmp = Vec2::Zero();
  int feet_in_contact = 0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  double base_height = 0.0;
  std::array<double, kNumLegs> grf_z{};   // commanded (plan node 0), N
  double grf_effort = 0.0;                 // sum over stance feet of |f_xy|, N (NaN without a plan)
  // The end-effector (world) and the reference in force; NaN while none is asked for.
  Vec3 ee = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 ee_reference = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 arm_q = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());  // ARM_STATE's joints; NaN: none yet
};
// An ARMPC plan's prediction of the arm's joints kArmPredictionAhead_s after it was made.
inline constexpr double kArmPredictionAhead_s = 0.25;
struct ArmPrediction {
  double t = 0.0;  // the time predicted for
  Vec3 q = Vec3::Zero();
};
struct PolygonSample {
  double t = 0.0;
  std::vector<Vec2> vertices;  // world x, y
};
struct EventSample {
  double t = 0.0;
  std::string kind;
  std::string text;
};
struct SessionSeries {
  std::vector<TickSample> ticks;
  std::vector<PolygonSample> polygons;  // every 0.1 s and at every change of the contact set
  std::vector<EventSample> events;
  std::vector<ArmPrediction> arm_predictions;  // ARMPC plans only (a nominal plan's arm_state is zeros)
};

class SessionChecker {
 public:
  explicit SessionChecker(CheckParams params);

  void consume(const aliengo_state_t& m);
  void consume(const arm_state_t& m);
  void consume(const aliengo_command_t& m);
  void consume(const plan_t& m);
  void consume(const wrench_t& m);
  void consume(const sim_truth_t& m);
  void consume(const event_t& m);
  void consume(const teleop_t& m);  // its end-effector reference: the tracking error (eef_*)
  void warn(std::string text) { warnings_.push_back(std::move(text)); }

  // Evaluates the last state and builds the verdict. Call once.
  Verdict finish();
  const SessionSeries& series() const { return series_; }

 private:
  struct PlanSample {
    int64_t utime = 0;
    int64_t state_utime = -1;  // the ALIENGO_STATE it was computed from, -1 if unnamed
    std::array<double, 12> grf{};
    std::array<bool, kNumLegs> contact{};
    double margin = 0.0;
  };
  struct Timed3 {
    int64_t utime = 0;
    Vec3 a = Vec3::Zero();
    Vec3 b = Vec3::Zero();
  };
  struct EeReference {
    int64_t utime = 0;
    bool active = false;
    Vec3 position = Vec3::Zero();
  };
  struct TruthSample {
    int64_t utime = 0;
    double mass = 0.0;
    Vec3 com = Vec3::Zero(), com_acc = Vec3::Zero(), force = Vec3::Zero(), point = Vec3::Zero();
  };

  void evaluate(const aliengo_state_t& s);
  void check_integrity(const aliengo_state_t& s);
  void resolve_plan_comparisons(bool final);
  void track_pulses(double t, double ee_force, double roll, double pitch);

  CheckParams p_;
  SessionSeries series_;
  std::vector<std::string> warnings_;

  bool have_pending_ = false;
  aliengo_state_t pending_;
  bool have_first_ = false;
  int64_t first_utime_ = 0;
  int64_t last_state_utime_ = 0;
  int64_t last_state_seq_ = -1;
  int64_t last_evaluated_utime_ = -1;
  Vec3 arm_q_ = Vec3::Zero();
  bool have_arm_ = false;

  // Recent messages (short histories, so that a message of the same tick logged just after its
  // state is still matched to it).
  std::deque<PlanSample> plans_;
  std::deque<TruthSample> truths_;
  std::deque<Timed3> wrenches_;
  std::deque<PlanSample> plans_to_compare_;
  std::deque<std::pair<int64_t, double>> recent_margins_;  // (state utime, recomputed margin)

  // Accumulators.
  Metrics m_;
  double margin_sum_ = 0.0;
  double pitch_sq_ = 0.0, roll_sq_ = 0.0;
  long attitude_ticks_ = 0;
  double grf_sum_ = 0.0;
  double grf_peak_ = 0.0;
  long grf_ticks_ = 0;
  long two_foot_ticks_ = 0;
  // Disturbance pulses: the one under way (start time, or NaN) and those ended, not yet recovered.
  double pulse_start_t_ = std::numeric_limits<double>::quiet_NaN();
  std::deque<std::size_t> unrecovered_pulses_;  // indices into m_.pulse_recovery_s
  double observer_sq_ = 0.0;
  long observer_ticks_ = 0;
  std::deque<EeReference> ee_references_;
  int64_t ee_reference_start_utime_ = -1;  // the first active one's
  Vec3 ee_error_sq_ = Vec3::Zero(), ee_error_max_ = Vec3::Zero();
  long ee_ticks_ = 0;
  double disagreement_sum_ = 0.0;
  long disagreement_count_ = 0;
  double ground_z_ = 0.0;
  bool have_ground_ = false;
  bool saw_truth_ = false, saw_wrench_ = false;
  std::array<bool, kNumLegs> last_contact_{};
  double last_polygon_t_ = -1e9;
  double state_period_sum_ = 0.0;
};

}  // namespace zimp::checks

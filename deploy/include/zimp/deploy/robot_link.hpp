#pragma once
// The robot's low-level side as zimp-bridge sees it: the latest sensor state (with when it came,
// on the bridge's clock) and a command sent each tick. SimLink (zimp-sim in realtime on a
// private LCM URL, below) and UnitreeLink (unitree_link.hpp: the Unitree legacy SDK's UDP, in a
// build with the SDK).

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "zimp/aliengo_command_t.hpp"
#include "zimp/aliengo_state_t.hpp"
#include "zimp/checked_subscription.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/common/process.hpp"

namespace zimp::deploy {

class RobotLink {
 public:
  virtual ~RobotLink() = default;
  // Takes what arrived, without blocking; `now_us` (bridge clock) stamps it.
  virtual void poll(int64_t now_us) = 0;
  virtual const aliengo_state_t* latest_state() const = 0;  // nullptr before the first
  virtual int64_t latest_state_received_us() const = 0;
  // The states that arrived since the last call, oldest first (the last is latest_state()).
  virtual std::vector<aliengo_state_t> take_arrived() = 0;
  virtual void send(const aliengo_command_t& command) = 0;
  // Why the link is gone ("zimp-sim exited with code 0"), nullopt while it works.
  virtual std::optional<std::string> ended() = 0;
  virtual bool ended_cleanly() const = 0;  // the end was the robot's own (the scenario ran out)
};

// A robot state as a robot gives it: the simulator's true base pose and twist dropped (position
// and linear velocity zero, orientation and angular velocity the IMU's, BASE_FROM_ESTIMATOR), as
// the Unitree link's states have them. What a link gives the bridge is what ZIMP_ROBOT_STATE
// records, so no truth reaches the bus that way either.
aliengo_state_t sensors_only(const aliengo_state_t& m);

struct SimLinkOptions {
  std::string scenario;       // zimp-sim --config
  std::string sim_binary;     // zimp-sim
  std::string private_url;    // empty: a reserved private port
  double duration_s = -1;     // > 0: instead of the scenario's
  std::string sim_log;        // zimp-sim's stdout and stderr ("" : /dev/null)
};

// zimp-sim in realtime on a private URL: its ALIENGO_STATE is the robot's sensors (its base
// fields, the simulator's truth, are dropped as they arrive: sensors_only), the
// command goes to its ALIENGO_COMMAND. What only the simulator has (SIM_TRUTH), the scenario's
// operator (ZIMP_TELEOP), its terrain, events and the arm's encoders (ARM_STATE) are forwarded to
// the public bus as they come. zimp-sim is started and watched here: it never outlives the bridge.
class SimLink : public RobotLink {
 public:
  SimLink(const SimLinkOptions& options, lcm::LCM& public_bus);
  ~SimLink() override;
  SimLink(const SimLink&) = delete;
  SimLink& operator=(const SimLink&) = delete;

  void poll(int64_t now_us) override;
  const aliengo_state_t* latest_state() const override { return have_state_ ? &state_ : nullptr; }
  int64_t latest_state_received_us() const override { return state_received_us_; }
  std::vector<aliengo_state_t> take_arrived() override { return std::exchange(arrived_, {}); }
  void send(const aliengo_command_t& command) override;
  std::optional<std::string> ended() override;
  bool ended_cleanly() const override { return clean_; }

  const std::string& private_url() const { return url_; }
  pid_t sim_pid() const { return sim_ ? sim_->pid() : -1; }
  void stop();  // SIGINT to zimp-sim (it publishes its sim_end), then wait

 private:
  static void forward(const lcm::ReceiveBuffer* rbuf, const std::string& channel, SimLink* self);
  std::optional<LcmPortReservation> port_;
  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
  lcm::LCM& public_bus_;
  std::unique_ptr<CheckedSubscription<aliengo_state_t>> states_;
  std::vector<lcm::Subscription*> forwarded_;
  std::optional<Process> sim_;
  aliengo_state_t state_;
  std::vector<aliengo_state_t> arrived_;
  bool have_state_ = false;
  int64_t state_received_us_ = 0;
  int64_t polling_us_ = 0;
  bool clean_ = false;
};

}  // namespace zimp::deploy

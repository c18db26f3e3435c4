#pragma once
// The Aliengo through the Unitree legacy SDK's low level (UDP to the motion controller): the
// robot link zimp-bridge drives on the robot. Built only when CMake finds the SDK
// (-DZIMP_UNITREE_SDK_DIR=..., deploy/README.md "The Unitree link"); the mapping between the SDK's
// structs and our messages is unitree_low_level.hpp, tested in every build.

#include <memory>

#include "zimp/deploy/robot_link.hpp"
#include "zimp/deploy/unitree_low_level.hpp"

namespace zimp::deploy {

class UnitreeLink : public RobotLink {
 public:
  explicit UnitreeLink(const UnitreeLinkParams& params);
  ~UnitreeLink() override;
  UnitreeLink(const UnitreeLink&) = delete;
  UnitreeLink& operator=(const UnitreeLink&) = delete;

  void poll(int64_t now_us) override;
  const aliengo_state_t* latest_state() const override { return have_state_ ? &state_ : nullptr; }
  int64_t latest_state_received_us() const override { return state_received_us_; }
  std::vector<aliengo_state_t> take_arrived() override { return std::exchange(arrived_, {}); }
  void send(const aliengo_command_t& command) override;
  // The robot never ends a session by itself; a link that stops answering is the supervisor's
  // stale-state fault, not an end.
  std::optional<std::string> ended() override { return std::nullopt; }
  bool ended_cleanly() const override { return false; }

 private:
  struct Sdk;  // the SDK's UDP, Safety, LowCmd and LowState (unitree_link.cpp only)
  UnitreeLinkParams params_;
  std::unique_ptr<Sdk> sdk_;
  aliengo_state_t state_{};
  std::vector<aliengo_state_t> arrived_;
  bool have_state_ = false;
  int64_t state_received_us_ = 0;
  int64_t seq_ = 0;
  std::uint32_t last_tick_ = 0;
};

}  // namespace zimp::deploy

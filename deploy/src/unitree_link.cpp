// Compiled only with the Unitree legacy SDK (deploy/CMakeLists.txt, ZIMP_UNITREE_SDK_DIR). Written
// against the low-level API its releases for the Aliengo share (v3.2 to v3.3.x): UDP(localPort,
// targetIP, targetPort, sendLength, recvLength), InitCmdData, Recv / GetRecv, SetSend / Send,
// Safety(LeggedType::Aliengo).PowerProtect. Not built or run on the project's machines (no SDK,
// no robot): deploy/README.md says so.

#include "zimp/deploy/unitree_link.hpp"

#include "unitree_legged_sdk/unitree_legged_sdk.h"

namespace zimp::deploy {

namespace sdk = UNITREE_LEGGED_SDK;

struct UnitreeLink::Sdk {
  explicit Sdk(const UnitreeLinkParams& p)
      : udp(static_cast<uint16_t>(p.local_port), p.robot_ip.c_str(), static_cast<uint16_t>(p.robot_port),
            static_cast<int>(sizeof(sdk::LowCmd)), static_cast<int>(sizeof(sdk::LowState))),
        safety(sdk::LeggedType::Aliengo) {
    udp.InitCmdData(cmd);
    cmd.levelFlag = sdk::LOWLEVEL;
  }
  sdk::UDP udp;
  sdk::Safety safety;
  sdk::LowCmd cmd{};
  sdk::LowState state{};
};

UnitreeLink::UnitreeLink(const UnitreeLinkParams& params) : params_(params), sdk_(std::make_unique<Sdk>(params)) {}

UnitreeLink::~UnitreeLink() = default;

void UnitreeLink::poll(int64_t now_us) {
  sdk_->udp.Recv();
  sdk_->udp.GetRecv(sdk_->state);
  // The motion controller's tick moves with each new LowState; the same tick is the same packet
  // (nothing new: the supervisor's freshness watchdog sees the gap).
  if (sdk_->state.tick == last_tick_ && have_state_) return;
  if (sdk_->state.tick == 0 && !have_state_) return;  // nothing received yet
  last_tick_ = sdk_->state.tick;
  state_ = state_from_low_state(sdk_->state, params_, now_us, seq_++);
  have_state_ = true;
  state_received_us_ = now_us;
  arrived_.push_back(state_);
}

void UnitreeLink::send(const aliengo_command_t& command) {
  low_cmd_from_command(command, sdk_->cmd);
  if (params_.power_protect_level > 0) sdk_->safety.PowerProtect(sdk_->cmd, sdk_->state, params_.power_protect_level);
  sdk_->udp.SetSend(sdk_->cmd);
  sdk_->udp.Send();
}

}  // namespace zimp::deploy

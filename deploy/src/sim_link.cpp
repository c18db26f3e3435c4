#include <string>
#include <vector>

#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/deploy/robot_link.hpp"

namespace zimp::deploy {

aliengo_state_t sensors_only(const aliengo_state_t& m) {
  aliengo_state_t s = m;
  s.base_source = aliengo_state_t::BASE_FROM_ESTIMATOR;
  for (int i = 0; i < 3; ++i) {
    s.base_position[i] = 0.0;
    s.base_linear_velocity[i] = 0.0;
    s.base_angular_velocity[i] = m.imu_gyro[i];
  }
  for (int i = 0; i < 4; ++i) s.base_orientation[i] = m.imu_orientation[i];
  return s;
}

SimLink::SimLink(const SimLinkOptions& o, lcm::LCM& public_bus) : public_bus_(public_bus) {
  if (o.private_url.empty()) {
    port_ = LcmPortReservation::reserve();
    url_ = port_->url();
  } else {
    url_ = o.private_url;
  }
  lcm_ = std::make_unique<lcm::LCM>(url_);
  if (!lcm_->good()) throw InputError("--sim-lcm-url '" + url_ + "': cannot open LCM");
  states_ = std::make_unique<CheckedSubscription<aliengo_state_t>>(
      *lcm_, channel::kAliengoState, [this](const lcm::ReceiveBuffer&, const aliengo_state_t& m) {
        state_ = sensors_only(m);
        arrived_.push_back(state_);
        have_state_ = true;
        state_received_us_ = polling_us_;
      });
  // Bytes as they came: the bridge does not read them, so it cannot be hurt by them; every
  // reader on the public bus checks what it decodes (checked_subscription.hpp).
  for (const char* ch : {channel::kArmState, channel::kSimTruth, channel::kTeleop, channel::kTerrain, channel::kEvent}) {
    lcm::Subscription* sub = lcm_->subscribeFunction(ch, &SimLink::forward, this);
    sub->setQueueCapacity(CheckedSubscription<aliengo_state_t>::kQueueCapacity);
    forwarded_.push_back(sub);
  }
  std::vector<std::string> argv = {o.sim_binary, "--config", o.scenario, "--timing", "realtime", "--lcm-url", url_};
  if (o.duration_s > 0) {
    argv.push_back("--duration");
    argv.push_back(std::to_string(o.duration_s));
  }
  sim_ = Process::start({"zimp-sim", argv, o.sim_log, ""});
}

SimLink::~SimLink() {
  if (sim_ && sim_->running()) sim_->stop(2.0);
  for (lcm::Subscription* s : forwarded_) lcm_->unsubscribe(s);
}

void SimLink::forward(const lcm::ReceiveBuffer* rbuf, const std::string& channel, SimLink* self) {
  self->public_bus_.publish(channel, rbuf->data, rbuf->data_size);
}

void SimLink::poll(int64_t now_us) {
  polling_us_ = now_us;
  while (lcm_->handleTimeout(0) > 0) {
  }
}

void SimLink::send(const aliengo_command_t& command) { lcm_->publish(channel::kAliengoCommand, &command); }

std::optional<std::string> SimLink::ended() {
  if (!sim_) return std::string("zimp-sim stopped");
  const std::optional<ExitStatus> st = sim_->poll();
  if (!st) return std::nullopt;
  clean_ = st->ok();
  if (clean_) poll(polling_us_);  // its last messages (sim_end)
  return "zimp-sim " + st->describe() + (clean_ ? "" : ": " + sim_->last_stderr_lines(3));
}

void SimLink::stop() {
  if (sim_ && sim_->running()) {
    sim_->stop(2.0);
    poll(polling_us_);
  }
}

}  // namespace zimp::deploy

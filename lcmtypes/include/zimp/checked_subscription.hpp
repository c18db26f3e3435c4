#pragma once
// Subscribing to a zimp channel without trusting what arrives on it. LCM's typed subscribe()
// runs the generated decode on every packet, and a packet with a damaged array count makes that
// decode resize a vector to it: an exception thrown through LCM's C dispatch, which ends the
// process. A node on the robot must survive any packet, so every node subscribes through this
// class: intact messages reach the handler, anything else is counted and reported to the node.

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "zimp/safe_decode.hpp"

namespace zimp {

template <typename T>
class CheckedSubscription {
 public:
  using OnMessage = std::function<void(const lcm::ReceiveBuffer& rbuf, const T& msg)>;
  using OnRefused = std::function<void(const std::string& channel, std::size_t size)>;

  // `on_refused` is called for each packet that is not exactly one intact T.
  CheckedSubscription(lcm::LCM& lcm, const std::string& channel, OnMessage on_message, OnRefused on_refused = {})
      : lcm_(lcm), on_message_(std::move(on_message)), on_refused_(std::move(on_refused)) {
    subscription_ = lcm_.subscribeFunction(channel, &CheckedSubscription::dispatch, this);
    subscription_->setQueueCapacity(kQueueCapacity);
  }
  ~CheckedSubscription() { lcm_.unsubscribe(subscription_); }
  CheckedSubscription(const CheckedSubscription&) = delete;  // LCM holds `this`
  CheckedSubscription& operator=(const CheckedSubscription&) = delete;

  std::uint64_t refused() const { return refused_; }

  // Messages LCM may hold for this subscription before the node handles them: 2 s of a 500 Hz
  // channel. LCM's default of 30 is 60 ms, and a node the machine delays that long lost states
  // (a realtime session went to damping on a 30 ms gap of ALIENGO_STATE under load).
  static constexpr int kQueueCapacity = 1000;

 private:
  static void dispatch(const lcm::ReceiveBuffer* rbuf, const std::string& channel, CheckedSubscription* self) {
    if (safe_decode(rbuf->data, rbuf->data_size, self->message_)) {
      self->on_message_(*rbuf, self->message_);
      return;
    }
    ++self->refused_;
    if (self->on_refused_) self->on_refused_(channel, rbuf->data_size);
  }

  lcm::LCM& lcm_;
  OnMessage on_message_;
  OnRefused on_refused_;
  lcm::Subscription* subscription_ = nullptr;
  T message_;  // reused between packets
  std::uint64_t refused_ = 0;
};

}  // namespace zimp

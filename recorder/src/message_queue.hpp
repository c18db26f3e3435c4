#pragma once
// The bounded queue between the receive thread and the writer thread. push() never blocks:
// a message that would exceed the memory cap is dropped and counted for its channel.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace zimp::recorder {

struct QueuedMessage {
  std::int64_t recv_utime = 0;
  std::string channel;
  std::vector<std::uint8_t> data;
  std::size_t cost() const { return data.size() + channel.size() + sizeof(QueuedMessage); }
};

class MessageQueue {
 public:
  explicit MessageQueue(std::uint64_t cap_bytes) : cap_(cap_bytes) {}

  void push(QueuedMessage&& m) {
    {
      std::lock_guard lock(mutex_);
      const std::size_t cost = m.cost();
      if (bytes_ + cost > cap_) {
        ++drops_[m.channel];
        return;
      }
      bytes_ += cost;
      peak_ = std::max(peak_, bytes_);
      items_.push_back(std::move(m));
    }
    ready_.notify_one();
  }

  // Waits up to `wait` for messages, then takes all of them and the drop counts since last time.
  template <typename Duration>
  void take(std::deque<QueuedMessage>& items, std::map<std::string, std::uint64_t>& drops, Duration wait) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, wait, [this] { return !items_.empty() || woken_; });
    woken_ = false;
    items.swap(items_);
    drops.swap(drops_);
    bytes_ = 0;
  }

  void wake() {
    {
      std::lock_guard lock(mutex_);
      woken_ = true;
    }
    ready_.notify_one();
  }

  std::uint64_t bytes() const {
    std::lock_guard lock(mutex_);
    return bytes_;
  }
  std::uint64_t peak_bytes() const {
    std::lock_guard lock(mutex_);
    return peak_;
  }

 private:
  const std::uint64_t cap_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<QueuedMessage> items_;
  std::map<std::string, std::uint64_t> drops_;
  std::uint64_t bytes_ = 0;
  std::uint64_t peak_ = 0;
  bool woken_ = false;
};

}  // namespace zimp::recorder

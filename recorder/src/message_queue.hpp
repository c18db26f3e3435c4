#pragma once
// The bounded queue between the receive thread and the writer thread. push() never blocks:
// a message that would exceed the memory cap is dropped and counted for its channel.
// push_waiting() waits for room instead (a producer in the same process).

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

  // For a producer that can wait (a session in one process): blocks while the queue is full
  // instead of dropping; only a message larger than the whole cap is dropped (and counted).
  // The writer is woken only once a batch is worth it (an eighth of the cap): it takes what is
  // there every 20 ms anyway, and a wake-up a message cost a session a tenth of its time.
  void push_waiting(QueuedMessage&& m) {
    bool wake = false;
    {
      std::unique_lock lock(mutex_);
      const std::size_t cost = m.cost();
      if (cost > cap_) {
        ++drops_[m.channel];
        return;
      }
      room_.wait(lock, [&] { return bytes_ + cost <= cap_; });
      bytes_ += cost;
      peak_ = std::max(peak_, bytes_);
      items_.push_back(std::move(m));
      wake = bytes_ > cap_ / 8;
    }
    if (wake) ready_.notify_one();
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
    room_.notify_all();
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
  std::condition_variable room_;
  std::deque<QueuedMessage> items_;
  std::map<std::string, std::uint64_t> drops_;
  std::uint64_t bytes_ = 0;
  std::uint64_t peak_ = 0;
  bool woken_ = false;
};

}  // namespace zimp::recorder

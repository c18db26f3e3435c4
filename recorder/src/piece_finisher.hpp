#pragma once
// Finishes closed pieces off the writer thread: hashes (and, when asked, zstd-compresses) each
// piece and writes its manifest beside it, so a large piece never stalls the recording.

#include <condition_variable>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

namespace zimp::recorder {

class PieceFinisher {
 public:
  PieceFinisher();
  ~PieceFinisher();
  // Queues a closed piece; `manifest` is completed with file, sha256, compressed and file_bytes.
  void finish(const std::string& path, bool compress, nlohmann::json manifest);
  // Waits for every queued piece; their manifests, in order.
  std::vector<nlohmann::json> wait_all();

 private:
  struct Job {
    std::string path;
    bool compress;
    nlohmann::json manifest;
  };
  void run();
  static nlohmann::json finish_one(Job job);

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Job> jobs_;
  std::vector<nlohmann::json> done_;
  bool closing_ = false;
  std::thread worker_;
};

}  // namespace zimp::recorder

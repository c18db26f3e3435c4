#include "piece_finisher.hpp"

#include <filesystem>
#include <fstream>
#include <vector>

#include "zimp/recorder/byte_stream.hpp"
#include "zimp/recorder/log_tools.hpp"
#include "zimp/common/sha256.hpp"

namespace zimp::recorder {

PieceFinisher::PieceFinisher() : worker_([this] { run(); }) {}

PieceFinisher::~PieceFinisher() { wait_all(); }

void PieceFinisher::finish(const std::string& path, bool compress, nlohmann::json manifest) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back({path, compress, std::move(manifest)});
  }
  cv_.notify_one();
}

std::vector<nlohmann::json> PieceFinisher::wait_all() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  cv_.notify_one();
  if (worker_.joinable()) worker_.join();
  return done_;
}

void PieceFinisher::run() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return !jobs_.empty() || closing_; });
      if (jobs_.empty()) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    nlohmann::json m = finish_one(std::move(job));
    std::lock_guard lock(mutex_);
    done_.push_back(std::move(m));
  }
}

namespace {

// Compresses PATH into PATH.zst; the plain piece is removed only once the copy is complete.
std::string compress_piece(const std::string& path) {
  const std::string zst = path + ".zst";
  auto in = open_byte_source(path);
  auto out = create_byte_sink(zst, true);
  std::vector<std::uint8_t> buf(1 << 20);
  while (const std::size_t n = in->read(buf.data(), buf.size())) out->write(buf.data(), n);
  out->close();
  std::filesystem::remove(path);
  return zst;
}

}  // namespace

nlohmann::json PieceFinisher::finish_one(Job job) {
  nlohmann::json& m = job.manifest;
  std::string path = job.path;
  try {
    if (job.compress) path = compress_piece(path);
    m["sha256"] = sha256_file(path);
  } catch (const LogError& e) {  // the piece itself is kept; the manifest says what went wrong
    m["finish_error"] = e.what();
  }
  std::error_code ec;
  m["file"] = std::filesystem::path(path).filename().string();
  m["path"] = path;
  m["compressed"] = has_zst_suffix(path);
  m["file_bytes"] = std::filesystem::file_size(path, ec);
  const std::string manifest_path = manifest_path_for(path);
  const std::string tmp = manifest_path + ".tmp";
  {
    std::ofstream out(tmp);
    out << m.dump(2) << "\n";
  }
  std::filesystem::rename(tmp, manifest_path, ec);
  if (ec) m["finish_error"] = manifest_path + ": cannot write (" + ec.message() + ")";
  return m;
}

}  // namespace zimp::recorder

#include "zimp/recorder/log_writer.hpp"

#include <algorithm>
#include <cstring>

#include "zimp/recorder/log_format.hpp"

namespace zimp::recorder {

LogWriter::LogWriter(const std::string& path, bool compress) : path_(path), sink_(create_byte_sink(path, compress)) {}
LogWriter::LogWriter(LogWriter&&) noexcept = default;
LogWriter& LogWriter::operator=(LogWriter&&) noexcept = default;

LogWriter::~LogWriter() {
  try {
    close();
  } catch (const std::exception&) {  // a destructor must not throw; close() reports errors
  }
}

void LogWriter::write(std::int64_t timestamp_us, std::string_view channel, const void* data, std::size_t size) {
  if (!sink_) throw LogError(path_ + ": write after close");
  if (channel.empty() || channel.size() > kMaxChannelBytes) throw LogError(path_ + ": bad channel name length");
  if (size > kMaxDataBytes) throw LogError(path_ + ": " + std::string(channel) + ": message too large");
  // One sink write per event, so the file only ever ends between events (see discard_partial).
  const std::size_t total = kEventHeaderBytes + channel.size() + size;
  event_.resize(total);
  std::uint8_t* header = event_.data();
  store_be32(header, kSyncWord);
  store_be64(header + 4, events_);
  store_be64(header + 12, static_cast<std::uint64_t>(timestamp_us));
  store_be32(header + 20, static_cast<std::uint32_t>(channel.size()));
  store_be32(header + 24, static_cast<std::uint32_t>(size));
  std::copy(channel.begin(), channel.end(), event_.begin() + kEventHeaderBytes);
  if (size > 0) std::memcpy(event_.data() + kEventHeaderBytes + channel.size(), data, size);
  try {
    sink_->write(event_.data(), total);
  } catch (const DiskFullError&) {
    // Keep the file a valid log: cut off a half-written event (plain files; zstd cannot be cut).
    sink_->discard_partial();
    throw;
  }
  bytes_ += total;
  ++events_;
}

void LogWriter::flush() {
  if (sink_) sink_->flush();
}

void LogWriter::sync() {
  if (sink_) sink_->sync();
}

void LogWriter::close() {
  if (!sink_) return;
  auto sink = std::move(sink_);
  sink->close();
}

}  // namespace zimp::recorder

#include "zimp/recorder/log_reader.hpp"

#include <algorithm>
#include <cstring>

#include "zimp/recorder/log_format.hpp"
#include "zimp/recorder/zimp_message.hpp"

namespace zimp::recorder {
namespace {

constexpr std::size_t kWindow = 1 << 20;
constexpr std::uint8_t kSyncBytes[4] = {0xED, 0xA1, 0xDA, 0x01};

bool printable(const std::uint8_t* p, std::size_t n) {
  return std::all_of(p, p + n, [](std::uint8_t c) { return c >= 0x20 && c < 0x7f; });
}

}  // namespace

LogReader::LogReader(const std::string& path) : path_(path), source_(open_byte_source(path)) {
  stream_size_ = source_->size();
  buf_.resize(kWindow);
}

LogReader::~LogReader() = default;

std::size_t LogReader::fill(std::size_t n) {
  if (end_ - pos_ >= n || eof_) return end_ - pos_;
  if (pos_ > 0) {  // slide the unread bytes to the front
    std::memmove(buf_.data(), buf_.data() + pos_, end_ - pos_);
    base_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (buf_.size() < n) buf_.resize(n);
  // Read a whole window when we can: fewer syscalls; n only bounds how much we must have.
  while (end_ < n && !eof_) {
    const std::size_t got = source_->read(buf_.data() + end_, buf_.size() - end_);
    if (got == 0) eof_ = true;
    end_ += got;
  }
  return end_ - pos_;
}

// Whether the bytes at pos_ start an event we can trust; `total` is its length on success.
bool LogReader::plausible_event_at_pos(std::size_t avail, std::size_t& total) {
  if (avail < kEventHeaderBytes) return false;
  const std::uint8_t* h = buf_.data() + pos_;
  if (load_be32(h) != kSyncWord) return false;
  const std::uint32_t channel_len = load_be32(h + 20);
  const std::uint32_t data_len = load_be32(h + 24);
  if (channel_len == 0 || channel_len > kMaxChannelBytes || data_len > kMaxDataBytes) return false;
  total = kEventHeaderBytes + channel_len + data_len;
  if (stream_size_ && offset() + total > *stream_size_) return false;
  // One more word: the next event's sync (or the end of the file) confirms the lengths.
  avail = fill(total + 4);
  if (avail < total) return false;
  h = buf_.data() + pos_;
  if (!printable(h + kEventHeaderBytes, channel_len)) return false;
  const std::size_t after = avail - total;
  const bool followed = after >= 4 ? std::memcmp(h + total, kSyncBytes, 4) == 0
                                   : std::memcmp(h + total, kSyncBytes, after) == 0;
  if (followed) return true;
  // No sync word after the event: either its length is damaged or the next event is. A zimp
  // message settles it by decoding to exactly its length. Other data is trusted only where an
  // event must start (right after an intact one) and when no sync word hides inside it (which
  // would mean the length runs over the next event).
  const std::uint8_t* body = h + kEventHeaderBytes;
  if (zimp_stamp(body + channel_len, data_len)) return decodes_exactly(body + channel_len, data_len);
  // A sync word starting anywhere inside the event, even one straddling its end, counts.
  const bool contiguous = !damage_begin_;
  const std::uint8_t* scan_end = h + std::min(avail, total + 3);
  return contiguous && std::search(body, scan_end, kSyncBytes, kSyncBytes + 4) == scan_end;
}

// Advances pos_ past the current byte to the next candidate sync word (or the end).
void LogReader::skip_to_next_sync() {
  ++pos_;
  for (;;) {
    const std::uint8_t* begin = buf_.data() + pos_;
    const std::uint8_t* end = buf_.data() + end_;
    const std::uint8_t* hit = std::search(begin, end, kSyncBytes, kSyncBytes + 4);
    if (hit != end) {
      pos_ = static_cast<std::size_t>(hit - buf_.data());
      return;
    }
    // Keep the last 3 bytes: a sync word may straddle the window edge.
    const std::size_t keep = std::min<std::size_t>(3, end_ - pos_);
    pos_ = end_ - keep;
    if (eof_) {
      pos_ = end_;
      return;
    }
    fill(keep + kWindow / 2);
    if (end_ - pos_ <= keep && eof_) {
      pos_ = end_;
      return;
    }
  }
}

void LogReader::open_damage(const char* reason) {
  if (damage_begin_) return;
  damage_begin_ = offset();
  damage_reason_ = reason;
}

void LogReader::close_damage(std::uint64_t end, const std::string& extra_reason) {
  if (!damage_begin_) {
    if (extra_reason.empty()) return;
    damage_begin_ = end;  // a zstd error with nothing undecodable before it: an empty range
  }
  std::string reason = damage_reason_;
  if (!extra_reason.empty()) reason = reason.empty() ? extra_reason : reason + "; " + extra_reason;
  damaged_bytes_ += end - *damage_begin_;
  ++damaged_range_count_;
  if (ranges_.size() < kMaxKeptRanges) ranges_.push_back({*damage_begin_, end, reason});
  damage_begin_.reset();
  damage_reason_.clear();
}

const LogEvent* LogReader::next() {
  for (;;) {
    const std::size_t avail = fill(kEventHeaderBytes);
    if (avail == 0) {
      close_damage(offset(), source_->error());
      return nullptr;
    }
    std::size_t total = 0;
    if (plausible_event_at_pos(avail, total)) {
      close_damage(offset());
      const std::uint8_t* h = buf_.data() + pos_;
      const std::uint32_t channel_len = load_be32(h + 20);
      event_.event_number = static_cast<std::int64_t>(load_be64(h + 4));
      event_.timestamp_us = static_cast<std::int64_t>(load_be64(h + 12));
      event_.channel = std::string_view(reinterpret_cast<const char*>(h + kEventHeaderBytes), channel_len);
      event_.data = h + kEventHeaderBytes + channel_len;
      event_.size = load_be32(h + 24);
      event_.offset = offset();
      pos_ += total;
      return &event_;
    }
    const bool at_sync = avail >= 4 && std::memcmp(buf_.data() + pos_, kSyncBytes, 4) == 0;
    open_damage(!at_sync ? (avail < 4 ? "truncated tail" : "bad sync word")
                         : (avail < kEventHeaderBytes ? "truncated event header" : "implausible or truncated event"));
    skip_to_next_sync();
  }
}

}  // namespace zimp::recorder

#pragma once
// Streams the events of an LCM log (plain or zstd), reading past damage.
//
//   zimp::recorder::LogReader reader("run.lcmlog");
//   while (const auto* ev = reader.next()) { ev->channel; ev->timestamp_us; ev->data; ev->size; }
//   reader.damaged_bytes();   // bytes that belong to no intact event
//
// Damage (a torn tail after kill -9, overwritten bytes, a bad sync word, an absurd length) never
// stops the reader: it marks the bytes as damaged and scans for the next sync word whose header
// is plausible (lengths within limits and the file, printable channel name) and whose event is
// followed by another sync word or the end of the file (or, for zimp types, decodes exactly).
// Memory is one event plus a 1 MiB window, whatever the file size.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "zimp/recorder/byte_stream.hpp"

namespace zimp::recorder {

// One event; its views stay valid until the next call to next().
struct LogEvent {
  std::int64_t event_number = 0;
  std::int64_t timestamp_us = 0;  // receive time written by the recorder (wall clock)
  std::string_view channel;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint64_t offset = 0;  // of the sync word in the (decompressed) stream
};

// Bytes [begin, end) of the (decompressed) stream that belong to no intact event.
struct DamagedRange {
  std::uint64_t begin = 0;
  std::uint64_t end = 0;
  std::string reason;  // what was found at `begin`
};

class LogReader {
 public:
  // Throws LogError "PATH: cannot open (...)".
  explicit LogReader(const std::string& path);
  ~LogReader();
  LogReader(const LogReader&) = delete;
  LogReader& operator=(const LogReader&) = delete;

  // The next intact event, or nullptr at the end of the file. Throws LogError only on I/O errors.
  const LogEvent* next();

  const std::string& path() const { return path_; }
  std::uint64_t damaged_bytes() const { return damaged_bytes_; }
  std::uint64_t damaged_range_count() const { return damaged_range_count_; }
  // The first kMaxKeptRanges damaged ranges (counts and bytes above cover all of them).
  const std::vector<DamagedRange>& damaged_ranges() const { return ranges_; }
  static constexpr std::size_t kMaxKeptRanges = 1000;
  // Bytes of the (decompressed) stream consumed so far; at the end, its length.
  std::uint64_t offset() const { return base_ + pos_; }

 private:
  std::size_t fill(std::size_t n);  // makes n bytes available at pos_ if the file has them
  bool plausible_event_at_pos(std::size_t avail, std::size_t& total);
  void skip_to_next_sync();
  void open_damage(const char* reason);
  void close_damage(std::uint64_t end, const std::string& extra_reason = {});

  std::string path_;
  std::unique_ptr<ByteSource> source_;
  std::optional<std::uint64_t> stream_size_;
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;  // next unread byte in buf_
  std::size_t end_ = 0;  // end of valid bytes in buf_
  std::uint64_t base_ = 0;  // stream offset of buf_[0]
  bool eof_ = false;
  LogEvent event_;

  std::optional<std::uint64_t> damage_begin_;
  std::string damage_reason_;
  std::uint64_t damaged_bytes_ = 0;
  std::uint64_t damaged_range_count_ = 0;
  std::vector<DamagedRange> ranges_;
};

}  // namespace zimp::recorder

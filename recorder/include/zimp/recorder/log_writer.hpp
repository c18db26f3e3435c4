#pragma once
// Writes an LCM log, plain or zstd-compressed, event by event. Event numbers count from 0.
// Every event goes out whole or not at all as far as the file is concerned: on a full disk the
// writer cuts the file back to the last complete event and throws DiskFullError.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "zimp/recorder/byte_stream.hpp"

namespace zimp::recorder {

class LogWriter {
 public:
  // Creates (truncates) PATH; compressed when `compress` is set (conventionally PATH ends in .zst).
  // Throws LogError / DiskFullError naming PATH.
  explicit LogWriter(const std::string& path, bool compress = false);
  // Compressed when PATH ends in ".zst".
  static LogWriter for_path(const std::string& path) { return LogWriter(path, has_zst_suffix(path)); }
  LogWriter(LogWriter&&) noexcept;
  LogWriter& operator=(LogWriter&&) noexcept;
  ~LogWriter();  // closes quietly if close() was not called

  void write(std::int64_t timestamp_us, std::string_view channel, const void* data, std::size_t size);
  void flush();  // to the kernel: a kill -9 after this loses nothing written before it
  void sync();   // to the disk: survives power loss
  void close();

  const std::string& path() const { return path_; }
  std::uint64_t events() const { return events_; }
  std::uint64_t bytes() const { return bytes_; }  // log bytes given to write(), before compression

 private:
  std::string path_;
  std::unique_ptr<ByteSink> sink_;
  std::uint64_t events_ = 0;
  std::uint64_t bytes_ = 0;
  std::vector<std::uint8_t> event_;  // scratch: one event, header to data
};

}  // namespace zimp::recorder

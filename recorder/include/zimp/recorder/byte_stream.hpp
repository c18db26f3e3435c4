#pragma once
// Byte sources and sinks under the log reader and writer: a plain file, or a zstd stream.
// Reading picks zstd by the frame magic (not the file name), so a renamed piece still reads.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "zimp/common/error.hpp"

namespace zimp::recorder {

// A log file cannot be opened, read or written. what() is one line naming the file; bad input
// for the exit codes (common/error.hpp).
class LogError : public InputError {
 public:
  using InputError::InputError;
};

// Writing failed because the disk (or the quota) is full: recording stops cleanly on it.
class DiskFullError : public LogError {
 public:
  using LogError::LogError;
};

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Up to n bytes into dst; 0 at the end. Throws LogError on a read error. A damaged zstd frame
  // ends the stream (0) and sets error().
  virtual std::size_t read(std::uint8_t* dst, std::size_t n) = 0;
  // Size of the decoded stream when known before reading (plain files), for length checks.
  virtual std::optional<std::uint64_t> size() const = 0;
  // Why the stream ended early ("zstd: ..."), empty when it ended cleanly.
  virtual const std::string& error() const = 0;
};

// Opens PATH, plain or zstd-compressed. Throws LogError "PATH: cannot open (reason)".
std::unique_ptr<ByteSource> open_byte_source(const std::string& path);

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  // Buffers; one write() is flushed whole or not at all (see discard_partial). Throws DiskFullError on ENOSPC/EDQUOT, LogError on other write errors.
  virtual void write(const void* data, std::size_t n) = 0;
  // Pushes buffered bytes to the kernel (a completed zstd block for compressed sinks).
  virtual void flush() = 0;
  // flush() and fdatasync(): survives power loss up to this point.
  virtual void sync() = 0;
  // Finishes the stream (zstd epilogue) and closes the file.
  virtual void close() = 0;
  // Bytes in the file so far (compressed bytes for zstd sinks), counting what flush() pushed.
  virtual std::uint64_t file_bytes() const = 0;
  // Plain sinks only, after a failed write: drops the buffer and cuts the file back to the end of
  // the last write() that reached the file whole. Best effort.
  virtual void discard_partial() = 0;
};

// A new file at PATH (truncated). Compressed with zstd when `compress` is set.
std::unique_ptr<ByteSink> create_byte_sink(const std::string& path, bool compress);

// True when PATH's name ends in ".zst".
bool has_zst_suffix(const std::string& path);

}  // namespace zimp::recorder

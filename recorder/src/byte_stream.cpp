#include "zimp/recorder/byte_stream.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace zimp::recorder {
namespace {

std::string errno_text() { return std::strerror(errno); }

class FileSource : public ByteSource {
 public:
  FileSource(int fd, std::string path, std::optional<std::uint64_t> size) : fd_(fd), path_(std::move(path)), size_(size) {}
  ~FileSource() override { ::close(fd_); }
  std::size_t read(std::uint8_t* dst, std::size_t n) override {
    for (;;) {
      const ssize_t got = ::read(fd_, dst, n);
      if (got >= 0) return static_cast<std::size_t>(got);
      if (errno != EINTR) throw LogError(path_ + ": read failed (" + errno_text() + ")");
    }
  }
  std::optional<std::uint64_t> size() const override { return size_; }
  const std::string& error() const override { return error_; }

 private:
  int fd_;
  std::string path_;
  std::optional<std::uint64_t> size_;
  std::string error_;
};

// Streaming decompression with constant memory: one input and one output block.
class ZstdSource : public ByteSource {
 public:
  explicit ZstdSource(std::unique_ptr<FileSource> file) : file_(std::move(file)), in_(ZSTD_DStreamInSize()) {
    stream_ = ZSTD_createDStream();
    ZSTD_initDStream(stream_);
  }
  ~ZstdSource() override { ZSTD_freeDStream(stream_); }
  std::size_t read(std::uint8_t* dst, std::size_t n) override {
    if (done_) return 0;
    ZSTD_outBuffer out{dst, n, 0};
    while (out.pos == 0) {
      if (input_.pos == input_.size) {
        const std::size_t got = file_->read(in_.data(), in_.size());
        if (got == 0) {
          // A frame cut short (a piece killed while being compressed) is damage, not a clean end.
          if (!frame_complete_) error_ = "zstd: stream truncated";
          done_ = true;
          return 0;
        }
        input_ = ZSTD_inBuffer{in_.data(), got, 0};
      }
      const std::size_t rc = ZSTD_decompressStream(stream_, &out, &input_);
      if (ZSTD_isError(rc)) {
        error_ = std::string("zstd: ") + ZSTD_getErrorName(rc);
        done_ = true;
        return out.pos;
      }
      frame_complete_ = rc == 0;
    }
    return out.pos;
  }
  std::optional<std::uint64_t> size() const override { return std::nullopt; }
  const std::string& error() const override { return error_; }

 private:
  std::unique_ptr<FileSource> file_;
  std::vector<std::uint8_t> in_;
  ZSTD_inBuffer input_{nullptr, 0, 0};
  ZSTD_DStream* stream_ = nullptr;
  bool frame_complete_ = true;
  bool done_ = false;
  std::string error_;
};

// Plain file sink with its own buffer so that a write() never issues a syscall per event.
class FileSink : public ByteSink {
 public:
  FileSink(int fd, std::string path) : fd_(fd), path_(std::move(path)) { buf_.reserve(kBuffer); }
  ~FileSink() override {
    if (fd_ >= 0) ::close(fd_);
  }
  void write(const void* data, std::size_t n) override {
    const auto* p = static_cast<const std::uint8_t*>(data);
    if (buf_.size() + n > kBuffer) flush();
    if (n > kBuffer) {
      write_all(p, n);
      return;
    }
    buf_.insert(buf_.end(), p, p + n);
  }
  void flush() override {
    if (buf_.empty()) return;
    write_all(buf_.data(), buf_.size());
    buf_.clear();
  }
  void sync() override {
    flush();
    if (::fdatasync(fd_) != 0 && errno != EINVAL) fail("sync failed");
  }
  void close() override {
    if (fd_ < 0) return;
    flush();
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("close failed");
  }
  std::uint64_t file_bytes() const override { return logical_bytes(); }
  void discard_partial() override {
    buf_.clear();
    if (fd_ >= 0 && ::ftruncate(fd_, static_cast<off_t>(committed_)) == 0) written_ = committed_;
  }
  // Bytes given to write() so far, buffered or not.
  std::uint64_t logical_bytes() const { return written_ + buf_.size(); }

 private:
  static constexpr std::size_t kBuffer = 1 << 20;
  void write_all(const std::uint8_t* p, std::size_t n) {
    while (n > 0) {
      const ssize_t put = ::write(fd_, p, n);
      if (put < 0) {
        if (errno == EINTR) continue;
        fail("write failed");
      }
      p += put;
      n -= static_cast<std::size_t>(put);
      written_ += static_cast<std::uint64_t>(put);
    }
    committed_ = written_;
  }
  [[noreturn]] void fail(const char* what) {
    const int e = errno;
    const std::string msg = path_ + ": " + what + " (" + std::strerror(e) + ")";
    if (e == ENOSPC || e == EDQUOT) throw DiskFullError(msg);
    throw LogError(msg);
  }
  int fd_;
  std::string path_;
  std::vector<std::uint8_t> buf_;
  std::uint64_t written_ = 0;
  std::uint64_t committed_ = 0;  // end of the last write that went out whole
};

class ZstdSink : public ByteSink {
 public:
  explicit ZstdSink(std::unique_ptr<FileSink> file) : file_(std::move(file)), out_(ZSTD_CStreamOutSize()) {
    stream_ = ZSTD_createCStream();
    ZSTD_initCStream(stream_, 3);
  }
  ~ZstdSink() override { ZSTD_freeCStream(stream_); }
  void write(const void* data, std::size_t n) override {
    ZSTD_inBuffer in{data, n, 0};
    while (in.pos < in.size) {
      ZSTD_outBuffer out{out_.data(), out_.size(), 0};
      check(ZSTD_compressStream(stream_, &out, &in));
      file_->write(out_.data(), out.pos);
    }
  }
  void flush() override {
    drain([this](ZSTD_outBuffer* out) { return ZSTD_flushStream(stream_, out); });
    file_->flush();
  }
  void sync() override {
    flush();
    file_->sync();
  }
  void close() override {
    if (closed_) return;
    closed_ = true;
    drain([this](ZSTD_outBuffer* out) { return ZSTD_endStream(stream_, out); });
    file_->close();
  }
  std::uint64_t file_bytes() const override { return file_->logical_bytes(); }
  void discard_partial() override {}

 private:
  template <typename Step>
  void drain(Step step) {
    for (;;) {
      ZSTD_outBuffer out{out_.data(), out_.size(), 0};
      const std::size_t left = step(&out);
      check(left);
      file_->write(out_.data(), out.pos);
      if (left == 0) return;
    }
  }
  static void check(std::size_t rc) {
    if (ZSTD_isError(rc)) throw LogError(std::string("zstd: ") + ZSTD_getErrorName(rc));
  }
  std::unique_ptr<FileSink> file_;
  std::vector<std::uint8_t> out_;
  ZSTD_CStream* stream_ = nullptr;
  bool closed_ = false;
};

}  // namespace

bool has_zst_suffix(const std::string& path) { return path.size() > 4 && path.compare(path.size() - 4, 4, ".zst") == 0; }

std::unique_ptr<ByteSource> open_byte_source(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw LogError(path + ": cannot open (" + errno_text() + ")");
  struct stat st {};
  std::optional<std::uint64_t> size;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) size = static_cast<std::uint64_t>(st.st_size);
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw LogError(path + ": is a directory");
  }
  std::uint8_t magic[4] = {};
  const ssize_t got = ::pread(fd, magic, sizeof magic, 0);
  auto file = std::make_unique<FileSource>(fd, path, size);
  const bool zstd = got == 4 && magic[0] == 0x28 && magic[1] == 0xB5 && magic[2] == 0x2F && magic[3] == 0xFD;
  if (zstd) return std::make_unique<ZstdSource>(std::move(file));
  return file;
}

std::unique_ptr<ByteSink> create_byte_sink(const std::string& path, bool compress) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int e = errno;
    const std::string msg = path + ": cannot create (" + std::strerror(e) + ")";
    if (e == ENOSPC || e == EDQUOT) throw DiskFullError(msg);
    throw LogError(msg);
  }
  auto file = std::make_unique<FileSink>(fd, path);
  if (compress) return std::make_unique<ZstdSink>(std::move(file));
  return file;
}

}  // namespace zimp::recorder

#pragma once
// SHA-256 (OpenSSL) for the log manifests' file hashes, the session event's config hashes and the
// terrain octree's.

#include <memory>
#include <string>
#include <string_view>

namespace zimp {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t size);
  std::string hex();  // lower-case hex digest; ends the computation

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::string sha256_hex(std::string_view text);
// Hash of a file's bytes as stored (streamed, constant memory). Throws InputError naming PATH.
std::string sha256_file(const std::string& path);

}  // namespace zimp

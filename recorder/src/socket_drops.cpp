#include "socket_drops.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "zimp/common/lcm_url.hpp"

namespace zimp::recorder {

std::optional<int> udpm_port(const std::string& url) {
  if (url.rfind("udpm://", 0) != 0) return std::nullopt;
  const std::string rest = url.substr(7, url.find('?') == std::string::npos ? std::string::npos : url.find('?') - 7);
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) return kLcmDefaultPort;
  try {
    return std::stoi(rest.substr(colon + 1));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::uint64_t> socket_drops(int port) {
  std::set<std::string> inodes;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
    const std::string target = std::filesystem::read_symlink(entry.path(), ec).string();
    if (!ec && target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::ifstream udp("/proc/net/udp");
  if (!udp) return std::nullopt;
  std::string line;
  std::getline(udp, line);  // header
  std::uint64_t drops = 0;
  bool found = false;
  while (std::getline(udp, line)) {
    // sl local_address rem_address st tx:rx tr:when retrnsmt uid timeout inode ref pointer drops
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, timer, retr, uid, timeout, inode, ref, pointer;
    std::uint64_t d = 0;
    if (!(f >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode >> ref >> pointer >> d)) continue;
    const auto colon = local.find(':');
    if (colon == std::string::npos || std::stoi(local.substr(colon + 1), nullptr, 16) != port || !inodes.count(inode)) continue;
    drops += d;
    found = true;
  }
  return found ? std::optional<std::uint64_t>(drops) : std::nullopt;
}

}  // namespace zimp::recorder

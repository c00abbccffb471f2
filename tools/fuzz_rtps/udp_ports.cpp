#include "udp_ports.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pf::fuzz {

std::vector<UdpSocket> parse_proc_net_udp(const std::string& text, const std::vector<uint64_t>& inodes) {
  std::vector<UdpSocket> out;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);  // column titles
  while (std::getline(lines, line)) {
    // sl local_address rem_address st tx:rx tr:when retrnsmt uid timeout inode ...
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, timer, retr, uid, timeout;
    uint64_t inode = 0;
    if (!(f >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode)) continue;
    if (std::find(inodes.begin(), inodes.end(), inode) == inodes.end()) continue;
    const auto colon = local.find(':');
    if (colon != 8) continue;  // an IPv6 line
    // The address is the kernel's in-memory word printed in hex: network order read little-endian.
    const uint32_t raw = static_cast<uint32_t>(std::stoul(local.substr(0, 8), nullptr, 16));
    const uint32_t host = ((raw & 0xff) << 24) | ((raw & 0xff00) << 8) | ((raw >> 8) & 0xff00) | (raw >> 24);
    out.push_back({host, static_cast<uint16_t>(std::stoul(local.substr(colon + 1), nullptr, 16))});
  }
  return out;
}

std::vector<UdpSocket> udp_sockets_of(pid_t pid) {
  namespace fs = std::filesystem;
  const fs::path fd_dir = fs::path("/proc") / std::to_string(pid) / "fd";
  std::error_code ec;
  fs::directory_iterator it(fd_dir, ec);
  if (ec) throw std::runtime_error("cannot list " + fd_dir.string() + ": " + ec.message());
  std::vector<uint64_t> inodes;
  for (const auto& entry : it) {
    const auto target = fs::read_symlink(entry.path(), ec).string();
    if (ec || target.rfind("socket:[", 0) != 0) continue;
    inodes.push_back(std::stoull(target.substr(8)));
  }
  std::ifstream udp(fs::path("/proc") / std::to_string(pid) / "net" / "udp");
  if (!udp) throw std::runtime_error("cannot read /proc/" + std::to_string(pid) + "/net/udp");
  std::stringstream text;
  text << udp.rdbuf();
  return parse_proc_net_udp(text.str(), inodes);
}

}  // namespace pf::fuzz

#pragma once
// The UDP ports a process listens on, read from /proc (its socket inodes, then /proc/net/udp):
// what a fuzzer aims at when told "every port of this process".
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pf::fuzz {

struct UdpSocket {
  uint32_t address_host_order = 0;  // 0x7f000001 for 127.0.0.1
  uint16_t port = 0;
};

// Parses /proc/net/udp text and keeps the sockets whose inode is in `inodes`.
std::vector<UdpSocket> parse_proc_net_udp(const std::string& text, const std::vector<uint64_t>& inodes);

// The sockets of a running process; throws std::runtime_error naming the pid if it cannot be read.
std::vector<UdpSocket> udp_sockets_of(pid_t pid);

}  // namespace pf::fuzz

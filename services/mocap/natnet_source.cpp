#include "mocap/natnet_source.hpp"

#include <sstream>

namespace pf::mocap {

NatNetSource::NatNetSource(const NatNetConfig& c)
    : client_([&] {
        mocap_source::natnet::ClientConfig cc;
        cc.server_address = c.server;
        cc.command_port = static_cast<uint16_t>(c.command_port);
        cc.local_address = c.local_address;
        cc.local_data_port = static_cast<uint16_t>(c.data_port);
        cc.keepalive_period_s = c.keepalive_period_s;
        return cc;
      }()) {}

bool NatNetSource::open(std::string* why) {
  if (!client_.connect(why)) return false;
  return true;
}

std::optional<mocap_source::Frame> NatNetSource::next(std::chrono::milliseconds timeout) {
  return client_.poll(timeout);
}

std::vector<std::string> NatNetSource::announced_bodies() const {
  std::vector<std::string> names;
  for (const auto& b : client_.bodies()) names.push_back(b.name);
  return names;
}

std::string NatNetSource::stats() const {
  const auto& c = client_.counters();
  const auto& v = client_.server().natnet_version;
  std::ostringstream out;
  out << "NatNet " << int(v[0]) << "." << int(v[1]) << ": " << c.packets << " packets, " << c.frames
      << " frames, " << c.duplicates << " duplicates, " << c.rejected << " rejected";
  for (const auto& [reason, n] : c.by_reason)
    out << " (" << mocap_source::to_string(reason) << " " << n << ")";
  return out.str();
}

}  // namespace pf::mocap

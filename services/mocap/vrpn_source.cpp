#include "mocap/vrpn_source.hpp"

#include <sstream>

namespace pf::mocap {

VrpnSource::VrpnSource(const VrpnConfig& c, const std::vector<std::string>& trackers,
                       double reconnect_period_s)
    : client_([&] {
        mocap_source::vrpn::ClientConfig cc;
        cc.host = c.host;
        cc.port = static_cast<uint16_t>(c.port);
        cc.trackers = trackers;
        cc.reconnect_period_s = reconnect_period_s;
        return cc;
      }()) {}

std::string VrpnSource::stats() const {
  const auto c = client_.counters();
  std::ostringstream out;
  out << "VRPN: " << c.messages << " messages, " << c.poses << " poses, " << c.rejected_total()
      << " rejected, " << c.reconnects << " reconnects";
  return out.str();
}

}  // namespace pf::mocap

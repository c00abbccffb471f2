#include "mocap/source_factory.hpp"

#include <stdexcept>

#include "mocap/natnet_source.hpp"
#include "mocap/replay_source.hpp"
#include "mocap/vrpn_source.hpp"
#include "mocap_source/mock_source.hpp"

namespace pf::mocap {

std::unique_ptr<mocap_source::MocapSource> make_source(const MocapConfig& config) {
  if (config.type == "mock") {
    auto bodies = config.mock.bodies;
    if (bodies.empty()) {
      // One body per mapped name, at the origin 1 m up: enough to see poses flow.
      for (const auto& b : config.bodies) {
        mocap_source::RigidBody rb;
        rb.name = b.name;
        rb.position = {0.0, 0.0, 1.0};
        bodies.push_back(rb);
      }
    }
    return std::make_unique<mocap_source::MockSource>(bodies, config.mock.rate_hz);
  }
  if (config.type == "replay") return std::make_unique<ReplaySource>(config.replay.file, config.replay.rate);
  if (config.type == "natnet") return std::make_unique<NatNetSource>(config.natnet);
  if (config.type == "vrpn") {
    std::vector<std::string> trackers;
    for (const auto& b : config.bodies) trackers.push_back(b.name);
    return std::make_unique<VrpnSource>(config.vrpn, trackers, config.reconnect_period_s);
  }
  throw std::invalid_argument("unknown mocap type '" + config.type +
                              "' (available: sim, mock, replay, natnet, vrpn)");
}

}  // namespace pf::mocap

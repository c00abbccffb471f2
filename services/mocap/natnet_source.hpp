#pragma once
// `type: natnet`: OptiTrack Motive over NatNet 3.0-4.1, unicast, behind the source interface.
#include "mocap/mocap_config.hpp"
#include "mocap_source/natnet/natnet_client.hpp"
#include "mocap_source/source.hpp"

namespace pf::mocap {

class NatNetSource final : public mocap_source::MocapSource {
 public:
  explicit NatNetSource(const NatNetConfig& config);
  const char* type() const override { return "natnet"; }
  // Motive has no velocity; its frames carry the tick timestamps that give latency and capture time.
  mocap_source::Capabilities capabilities() const override { return {false, true, true}; }
  bool open(std::string* why) override;
  std::optional<mocap_source::Frame> next(std::chrono::milliseconds timeout) override;
  std::vector<std::string> announced_bodies() const override;
  std::string stats() const override;

 private:
  mocap_source::natnet::NatNetClient client_;
};

}  // namespace pf::mocap

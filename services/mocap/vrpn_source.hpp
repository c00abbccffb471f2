#pragma once
// `type: vrpn`: a VRPN tracker server (Motive, Vicon Tracker, Qualisys...) over TCP, one tracker
// per mapped body name (NAME@host), behind the source interface.
#include <vector>

#include "mocap/mocap_config.hpp"
#include "mocap_source/source.hpp"
#include "mocap_source/vrpn/vrpn_client.hpp"

namespace pf::mocap {

class VrpnSource final : public mocap_source::MocapSource {
 public:
  VrpnSource(const VrpnConfig& config, const std::vector<std::string>& trackers, double reconnect_period_s);
  const char* type() const override { return "vrpn"; }
  // Pos_Quat only: no velocity, no latency; the stamp is the receive time.
  mocap_source::Capabilities capabilities() const override { return {}; }
  bool open(std::string* why) override { return client_.connected() || client_.connect(why); }
  std::optional<mocap_source::Frame> next(std::chrono::milliseconds timeout) override {
    return client_.poll(timeout);
  }
  std::string stats() const override;

 private:
  mocap_source::vrpn::VrpnClient client_;
};

}  // namespace pf::mocap

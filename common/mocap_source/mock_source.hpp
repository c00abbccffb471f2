#pragma once
// `type: mock`: fixed rigid bodies at a fixed rate, always built. For trying pf-mocap and the
// stack's wiring without a mocap system, and as the test double of a source.
#include <chrono>

#include "mocap_source/source.hpp"

namespace pf::mocap_source {

class MockSource final : public MocapSource {
 public:
  MockSource(std::vector<RigidBody> bodies, double rate_hz);
  const char* type() const override { return "mock"; }
  Capabilities capabilities() const override { return {}; }
  bool open(std::string* why) override;
  std::optional<Frame> next(std::chrono::milliseconds timeout) override;
  std::vector<std::string> announced_bodies() const override;
  std::string stats() const override;

 private:
  std::vector<RigidBody> bodies_;
  std::chrono::nanoseconds period_;
  std::chrono::steady_clock::time_point next_;
  uint64_t frame_ = 0;
};

}  // namespace pf::mocap_source

#pragma once
#include <atomic>

#include "dds/app.hpp"
#include "mocap/mocap_backend.hpp"

namespace pf::mocap {

// Publishes backend poses on pf/mocap/pose. Refuses non-finite poses: a garbage packet from a
// real system must never reach the controller.
class DdsPoseSink final : public PoseSink {
 public:
  DdsPoseSink(dds::Participant& participant, dds::QosSet qos);
  void publish(const MocapSample& sample) override;
  uint64_t published() const override { return published_; }
  uint64_t rejected() const { return rejected_; }

 private:
  dds::Writer<pf::msg::MocapPose> writer_;
  std::atomic<uint64_t> published_{0};
  std::atomic<uint64_t> rejected_{0};
};

}  // namespace pf::mocap

#include "mocap/dds_pose_sink.hpp"

#include <spdlog/spdlog.h>

#include "support/msg_convert.hpp"

namespace pf::mocap {

DdsPoseSink::DdsPoseSink(dds::Participant& participant, dds::QosSet qos)
    : writer_(participant.make_writer<pf::msg::MocapPosePubSubType>(dds::kMocapPose, qos)) {}

void DdsPoseSink::publish(const MocapSample& s) {
  if (!s.position.allFinite() || !s.orientation.coeffs().allFinite() || !s.velocity.allFinite()) {
    if (rejected_++ % 100 == 0)
      spdlog::warn("dropped a non-finite pose (frame {}), {} so far", s.frame_number, rejected_.load());
    return;
  }
  pf::msg::MocapPose m;
  m.vehicle_id(s.vehicle_id);
  m.stamp_ns(s.stamp_ns);
  m.frame_number(s.frame_number);
  m.tracking_valid(s.tracking_valid);
  m.position(service::to_array(s.position));
  m.orientation(service::to_array(s.orientation));
  m.velocity(service::to_array(s.velocity));
  if (writer_.write(m)) ++published_;
}

}  // namespace pf::mocap

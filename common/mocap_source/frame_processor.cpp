#include "mocap_source/frame_processor.hpp"

#include <set>
#include <stdexcept>

namespace pf::mocap_source {
namespace {
// A system that restarts (Motive relaunched) counts from 0 again: a frame number going back but
// captured this long after the last one is a restart, not a stale packet.
constexpr uint64_t kRestartAfterNs = 1'000'000'000;
}  // namespace

FrameProcessor::FrameProcessor(ProcessorConfig config) : config_(std::move(config)) {
  if (config_.bodies.empty()) throw std::invalid_argument("mocap body map is empty: name at least one body");
  std::set<uint32_t> vehicles;
  for (const auto& b : config_.bodies) {
    if (b.name.empty()) throw std::invalid_argument("mocap body map: a body without a name");
    if (bodies_.count(b.name))
      throw std::invalid_argument("mocap body map: body '" + b.name + "' named twice");
    if (!vehicles.insert(b.vehicle_id).second) {
      throw std::invalid_argument("mocap body map: vehicle " + std::to_string(b.vehicle_id) +
                                  " given two bodies");
    }
    bodies_.emplace(b.name, Body{b, VelocityEstimator(config_.velocity_cutoff_hz), std::nullopt});
    stats_[b.name];
  }
}

std::vector<std::string> FrameProcessor::missing_from(const std::vector<std::string>& announced) const {
  std::vector<std::string> out;
  const std::set<std::string> have(announced.begin(), announced.end());
  for (const auto& b : config_.bodies) {
    if (!have.count(b.name)) out.push_back(b.name);
  }
  return out;
}

std::vector<BodyPose> FrameProcessor::process(const Frame& frame) {
  if (last_frame_) {
    const bool restart = frame.capture_ns > last_capture_ns_ + kRestartAfterNs;
    if (frame.frame_number == *last_frame_ && !restart) {
      ++duplicates_;
      return {};
    }
    if (frame.frame_number < *last_frame_ && !restart) {
      ++out_of_order_;
      return {};
    }
  }
  last_frame_ = frame.frame_number;
  last_capture_ns_ = frame.capture_ns;
  ++frames_;
  std::vector<BodyPose> out;
  for (const auto& rb : frame.bodies) {
    auto it = bodies_.find(rb.name);
    if (it == bodies_.end()) continue;
    Body& body = it->second;
    BodyStats& st = stats_[rb.name];
    if (st.last_received_ns && frame.received_ns > st.last_received_ns) {
      const double rate = 1e9 / static_cast<double>(frame.received_ns - st.last_received_ns);
      st.rate_hz = st.rate_hz == 0.0 ? rate : st.rate_hz + 0.05 * (rate - st.rate_hz);
    }
    st.last_received_ns = frame.received_ns;
    st.latency_s = frame.latency_s;
    BodyPose pose;
    pose.vehicle_id = body.binding.vehicle_id;
    pose.name = rb.name;
    pose.stamp_ns = frame.capture_ns;
    pose.frame_number = frame.frame_number;
    const bool finite = rb.position.allFinite() && rb.orientation.coeffs().allFinite() &&
                        (!rb.velocity || rb.velocity->allFinite()) && rb.orientation.norm() > 0.5;
    if (!finite && rb.tracked) ++st.not_finite;
    pose.tracked = rb.tracked && finite;
    if (!pose.tracked) {
      // The fields of an untracked body mean nothing: the last good ones (or zero), never NaN.
      ++st.untracked;
      if (body.last) {
        pose.position = body.last->position;
        pose.orientation = body.last->orientation;
      }
      body.velocity.reset();
      out.push_back(pose);
      continue;
    }
    pose.position = to_world(config_.axes, rb.position);
    pose.orientation = to_world(config_.axes, rb.orientation.normalized());
    pose.velocity = rb.velocity ? Eigen::Vector3d(system_to_world(config_.axes) * *rb.velocity)
                                : body.velocity.update(pose.position, frame.capture_ns);
    ++st.poses;
    body.last = pose;
    out.push_back(pose);
  }
  return out;
}

}  // namespace pf::mocap_source

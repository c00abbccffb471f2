#pragma once
// What pf-mocap does with any system's frames before they become pf/mocap/pose: the body-name ->
// vehicle-id map (several vehicles from one process), the system's axes to ENU, a velocity where
// the system gives none, capture time into the stamp, duplicate and out-of-order frames dropped
// and counted, untracked bodies passed on as untracked, per-body rate and latency. No DDS.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mocap_source/axes.hpp"
#include "mocap_source/frame.hpp"
#include "mocap_source/velocity_estimator.hpp"

namespace pf::mocap_source {

struct BodyBinding {
  std::string name;         // as the mocap system names the rigid body
  uint32_t vehicle_id = 1;  // the vehicle its poses are published for
};

struct ProcessorConfig {
  std::vector<BodyBinding> bodies;
  UpAxis axes = UpAxis::Z;
  double velocity_cutoff_hz = 20.0;  // VelocityEstimator, for systems without velocity
};

struct BodyPose {
  uint32_t vehicle_id = 0;
  std::string name;
  uint64_t stamp_ns = 0;  // capture time (CLOCK_REALTIME)
  uint64_t frame_number = 0;
  bool tracked = true;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world ENU [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world [m/s]
};

struct BodyStats {
  uint64_t poses = 0, untracked = 0, not_finite = 0;
  double rate_hz = 0.0;             // smoothed from the intervals between its frames
  std::optional<double> latency_s;  // the system's, of its last frame
  uint64_t last_received_ns = 0;
};

class FrameProcessor {
 public:
  // Throws std::invalid_argument for an empty map, a body named twice or a vehicle id used twice.
  explicit FrameProcessor(ProcessorConfig config);

  // The poses of the mapped bodies in this frame; nothing for a duplicate or out-of-order frame.
  std::vector<BodyPose> process(const Frame& frame);

  uint64_t duplicates() const { return duplicates_; }
  uint64_t out_of_order() const { return out_of_order_; }
  uint64_t frames() const { return frames_; }
  const std::map<std::string, BodyStats>& stats() const { return stats_; }
  // The mapped names that `announced` (the system's list) does not contain.
  std::vector<std::string> missing_from(const std::vector<std::string>& announced) const;
  const ProcessorConfig& config() const { return config_; }

 private:
  struct Body {
    BodyBinding binding;
    VelocityEstimator velocity;
    std::optional<BodyPose> last;  // last tracked, for an untracked body's fields
  };
  ProcessorConfig config_;
  std::map<std::string, Body> bodies_;
  std::map<std::string, BodyStats> stats_;
  std::optional<uint64_t> last_frame_;
  uint64_t last_capture_ns_ = 0;
  uint64_t duplicates_ = 0, out_of_order_ = 0, frames_ = 0;
};

}  // namespace pf::mocap_source

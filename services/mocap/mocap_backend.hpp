#pragma once
// One small interface per motion-capture system. A backend produces rigid-body poses; the bridge
// publishes them. This issue ships `sim` (a measurement model over the plant's truth); NatNet
// (OptiTrack) and replay backends implement the same interface.
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

namespace pf::mocap {

struct MocapSample {
  uint32_t vehicle_id = 0;
  uint64_t stamp_ns = 0;  // measurement time
  uint64_t frame_number = 0;
  bool tracking_valid = true;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

class PoseSink {
 public:
  virtual ~PoseSink() = default;
  virtual void publish(const MocapSample& sample) = 0;
  virtual uint64_t published() const = 0;
};

class MocapBackend {
 public:
  virtual ~MocapBackend() = default;
  virtual const char* name() const = 0;
  // Produces poses into `sink` until a stop is requested (or the source ends); returns the exit code.
  virtual int run(PoseSink& sink) = 0;
};

}  // namespace pf::mocap

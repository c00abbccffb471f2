#pragma once
// What any motion-capture system delivers, in the system's own axes and units converted to SI:
// frames of named rigid bodies. No DDS, no sockets: protocol clients (NatNet, VRPN), the simulator
// and replays all produce this, and pf-mocap turns it into pf/mocap/pose.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pf::mocap_source {

struct RigidBody {
  std::string name;     // as the system names it (NatNet: from the model definition; VRPN: tracker name)
  int32_t id = -1;      // the system's id where it has one (NatNet streaming id; VRPN sensor), else -1
  bool tracked = true;  // false: the system says it lost the body (pose fields then meaningless)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // [m], system axes
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> system frame
  std::optional<Eigen::Vector3d> velocity;                          // [m/s] if the system gives one
  double mean_error_m = 0.0;                                        // marker residual where known
};

struct Frame {
  uint64_t frame_number = 0;  // the system's counter (VRPN: none -> the client counts)
  // When the cameras saw it, on the receiving host's CLOCK_REALTIME [ns], if the system lets us
  // tell (NatNet: receive time minus the frame's own latency); else the receive time.
  uint64_t capture_ns = 0;
  uint64_t received_ns = 0;         // CLOCK_REALTIME when the packet arrived [ns]
  std::optional<double> latency_s;  // system latency (capture -> transmit) if known
  std::vector<RigidBody> bodies;
};

// Why a packet was refused: each is counted by the client, none throws.
enum class ParseError {
  None,
  Truncated,       // shorter than its header or its own counts say
  BadSize,         // a size field that disagrees with the packet
  HugeCount,       // a count beyond what the packet could hold
  NotFinite,       // NaN/inf in a pose
  UnknownMessage,  // a message id / type this client does not handle
  BadVersion,      // a version this parser does not support
};
const char* to_string(ParseError e);

// CLOCK_REALTIME now [ns]: the clock of received_ns and capture_ns.
uint64_t realtime_now_ns();

}  // namespace pf::mocap_source

#pragma once
// A motion-capture system as pf-mocap sees it: something that delivers frames of named rigid
// bodies and says what it can tell (velocity, latency, capture time). Backends: mock, natnet,
// vrpn (this directory); the simulator's measurement model stays a lockstep sensor in pf-mocap.
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "mocap_source/frame.hpp"

namespace pf::mocap_source {

struct Capabilities {
  bool velocity = false;      // frames carry a velocity per body (else pf-mocap estimates one)
  bool latency = false;       // frames carry the system's latency
  bool capture_time = false;  // capture_ns is the cameras' time, not the receive time
};

class MocapSource {
 public:
  virtual ~MocapSource() = default;
  virtual const char* type() const = 0;
  virtual Capabilities capabilities() const = 0;
  // Connects (handshake, model definitions); false with the reason if it cannot now.
  virtual bool open(std::string* why) = 0;
  // The next frame, waiting up to `timeout`; nothing on timeout. Never throws on bad packets: those
  // are counted in stats().
  virtual std::optional<Frame> next(std::chrono::milliseconds timeout) = 0;
  // The rigid-body names the system announced (empty if it announces none, as VRPN).
  virtual std::vector<std::string> announced_bodies() const { return {}; }
  // One line for logs and health: packets, frames, rejections by reason.
  virtual std::string stats() const = 0;
};

}  // namespace pf::mocap_source

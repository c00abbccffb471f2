#pragma once
#include <string>
#include <vector>

#include "mocap_source/frame.hpp"
#include "mocap_source/frame_processor.hpp"
#include "support/clock_mode.hpp"

namespace pf::mocap {

struct SimBackendConfig {
  std::string noise = "none";  // none (= ideal: exact truth incl. velocity) | paper
  uint64_t seed = 1;
  double latency_s = 0.0;            // each pose reports the truth this long ago
  double dropout_probability = 0.0;  // a frame is lost with this probability (seeded)
  // Realtime: the truth reader sleeps between frames (sim::FrameNap) instead of waking at every
  // plant step. Off: woken for every sample, as in lockstep.
  bool sleep_between_frames = true;
  // Lockstep: without dropouts, latency or a fault each frame is certain, so the mocap promises
  // this many frames at a time and acks only the last of them (0: it acks every frame).
  uint64_t lockstep_promise_frames = 100;
};

struct MockConfig {
  double rate_hz = 100.0;
  std::vector<mocap_source::RigidBody> bodies;  // fixed poses, system axes
};

struct NatNetConfig {
  std::string server = "127.0.0.1";  // Motive's address
  int command_port = 1510;
  std::string local_address = "127.0.0.1";  // the interface to talk from
  int data_port = 0;                        // 0: frames on the command socket (unicast)
  double keepalive_period_s = 1.0;
};

struct VrpnConfig {
  std::string host = "127.0.0.1";
  int port = 3883;
};

struct ReplayConfig {
  std::string file;   // an MCAP recording with pf/mocap/pose
  double rate = 1.0;  // playback speed
};

struct MocapConfig {
  // sim: the measurement model over the plant's truth (lockstep or realtime). mock, natnet, vrpn:
  // a motion-capture system (realtime only).
  std::string type = "sim";
  service::ClockMode clock = service::ClockMode::Lockstep;
  std::string profile = "lab";  // the mocap rate defaults to this profile's position-loop rate
  double rate_hz = 0.0;         // 0: the profile's position rate
  SimBackendConfig sim;
  // This source's name in the lockstep protocol (its acks; the plant's lockstep.sensors lists it)
  // and in its health ("pf-<name>", which the plant's wait list names): a second simulated mocap
  // is a second name, e.g. mocap2.
  std::string lockstep_node = "mocap";
  std::string fault;  // --fault stop|freeze|untracked@SECONDS (lockstep tests; sim backend)
  // Systems other than sim:
  std::vector<mocap_source::BodyBinding> bodies;  // empty: one body named "vehicle<ID>" for --vehicle
  std::string axes = "z-up";                      // z-up | y-up (Motive's default)
  double velocity_cutoff_hz = 20.0;
  double stale_after_s = 0.1;  // a mapped body missing from the frames this long: published untracked
  double reconnect_period_s = 1.0;
  MockConfig mock;
  NatNetConfig natnet;
  VrpnConfig vrpn;
  ReplayConfig replay;
};

// Refuses unknown keys and bad values with the file and key path ("type" also reads as the older
// "backend").
MocapConfig load_mocap_config(const std::string& path);
MocapConfig parse_mocap_config(const std::string& yaml_text, const std::string& label);

}  // namespace pf::mocap

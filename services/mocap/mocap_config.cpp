#include "mocap/mocap_config.hpp"

#include <cmath>
#include <string>

#include "config/yaml_config.hpp"

namespace pf::mocap {
namespace {
constexpr uint64_t kMaxPromiseFrames = 1'000'000;  // the IDL's field is 32 bits; a promise is not a run

void read_port(const config::Node& n, const char* key, int& port) {
  if (!n.has(key)) return;
  double p = 0;
  n.read(key, p);
  if (p != std::floor(p) || p < 0 || p > 65535) n.fail_key(key, "a port is an integer in 0..65535");
  port = static_cast<int>(p);
}

MocapConfig read(const config::Node& root) {
  MocapConfig c;
  root.require_keys_within({"type", "backend", "clock", "profile", "rate_hz", "sim", "bodies", "axes",
                            "velocity_cutoff_hz", "stale_after_s", "reconnect_period_s", "mock", "natnet",
                            "vrpn", "replay", "lockstep_node"});
  if (root.has("type") && root.has("backend"))
    root.fail_key("backend", "give 'type' or its old name 'backend', not both");
  const char* type_key = root.has("backend") ? "backend" : "type";
  root.read_choice(type_key, c.type, {"sim", "mock", "natnet", "vrpn", "replay"});
  std::string clock = service::to_string(c.clock);
  root.read_choice("clock", clock, {"lockstep", "realtime"});
  c.clock = service::parse_clock_mode(clock);
  root.read("profile", c.profile);
  root.read("lockstep_node", c.lockstep_node);
  if (const std::string why = service::lockstep_node_problem(c.lockstep_node); !why.empty())
    root.fail_key("lockstep_node", why);
  root.read("rate_hz", c.rate_hz, {0.0, 1e5});
  if (root.has("sim")) {
    const auto s = root.child("sim");
    s.require_keys_within({"noise", "seed", "latency_s", "dropout_probability", "sleep_between_frames",
                           "lockstep_promise_frames"});
    s.read_choice("noise", c.sim.noise, {"none", "ideal", "paper"});
    if (c.sim.noise == "ideal") c.sim.noise = "none";
    s.read("seed", c.sim.seed);
    s.read("latency_s", c.sim.latency_s, {0.0, 10.0});
    s.read("dropout_probability", c.sim.dropout_probability, {0.0, 1.0});
    s.read("sleep_between_frames", c.sim.sleep_between_frames);
    s.read("lockstep_promise_frames", c.sim.lockstep_promise_frames);
    if (c.sim.lockstep_promise_frames > kMaxPromiseFrames)
      s.fail_key("lockstep_promise_frames", "at most " + std::to_string(kMaxPromiseFrames) + " frames, not " +
                                                std::to_string(c.sim.lockstep_promise_frames));
  }
  if (root.has("bodies")) {
    const auto list = root.child("bodies");
    if (!list.is_sequence()) list.fail("expected a list of {name: BODY, vehicle: ID}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto b = list.at(i);
      b.require_keys_within({"name", "vehicle"});
      mocap_source::BodyBinding binding;
      if (!b.has("name")) b.fail("missing key 'name' (the rigid body's name in the mocap system)");
      b.read("name", binding.name);
      double vehicle = 1;
      b.read("vehicle", vehicle, {0, 4294967295.0});
      if (vehicle != std::floor(vehicle)) b.fail_key("vehicle", "a vehicle id is an integer");
      binding.vehicle_id = static_cast<uint32_t>(vehicle);
      c.bodies.push_back(binding);
    }
  }
  root.read_choice("axes", c.axes, {"z-up", "y-up"});
  root.read("velocity_cutoff_hz", c.velocity_cutoff_hz, {0.0, 1000.0, true});
  root.read("stale_after_s", c.stale_after_s, {0.0, 60.0, true});
  root.read("reconnect_period_s", c.reconnect_period_s, {0.01, 600.0});
  if (root.has("mock")) {
    const auto m = root.child("mock");
    m.require_keys_within({"rate_hz", "bodies"});
    m.read("rate_hz", c.mock.rate_hz, {0.0, 10000.0, true});
    if (m.has("bodies")) {
      const auto list = m.child("bodies");
      if (!list.is_sequence()) list.fail("expected a list of {name, position, yaw_deg}");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const auto b = list.at(i);
        b.require_keys_within({"name", "position", "yaw_deg"});
        mocap_source::RigidBody rb;
        b.read("name", rb.name);
        b.read("position", rb.position, {-1000.0, 1000.0});
        double yaw_deg = 0.0;
        b.read("yaw_deg", yaw_deg, {-360.0, 360.0});
        rb.orientation =
            Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
        c.mock.bodies.push_back(rb);
      }
    }
  }
  if (root.has("natnet")) {
    const auto n = root.child("natnet");
    n.require_keys_within({"server", "command_port", "local_address", "data_port", "keepalive_period_s"});
    n.read("server", c.natnet.server);
    read_port(n, "command_port", c.natnet.command_port);
    n.read("local_address", c.natnet.local_address);
    read_port(n, "data_port", c.natnet.data_port);
    n.read("keepalive_period_s", c.natnet.keepalive_period_s, {0.01, 60.0});
    if (c.natnet.command_port == 0) n.fail_key("command_port", "port 0 cannot be a server's port");
  }
  if (root.has("vrpn")) {
    const auto v = root.child("vrpn");
    v.require_keys_within({"host", "port"});
    v.read("host", c.vrpn.host);
    read_port(v, "port", c.vrpn.port);
    if (c.vrpn.port == 0) v.fail_key("port", "port 0 cannot be a server's port");
  }
  if (root.has("replay")) {
    const auto r = root.child("replay");
    r.require_keys_within({"file", "rate"});
    r.read("file", c.replay.file);
    r.read("rate", c.replay.rate, {0.0, 100.0, true});
  }
  if (c.type == "replay" && c.replay.file.empty())
    root.fail_key("replay", "type replay needs replay.file (an MCAP recording)");
  return c;
}
}  // namespace

MocapConfig load_mocap_config(const std::string& path) {
  if (path.empty()) return {};
  return read(config::Node::load_file(path));
}

MocapConfig parse_mocap_config(const std::string& yaml_text, const std::string& label) {
  return read(config::Node::parse_string(yaml_text, label));
}

}  // namespace pf::mocap

#include "mocap/mocap_config.hpp"

#include "config/yaml_config.hpp"

namespace pf::mocap {

MocapConfig load_mocap_config(const std::string& path) {
  MocapConfig c;
  if (path.empty()) return c;
  const auto root = config::Node::load_file(path);
  root.require_keys_within({"backend", "clock", "profile", "rate_hz", "sim"});
  root.read_choice("backend", c.backend, {"sim"});
  std::string clock = service::to_string(c.clock);
  root.read_choice("clock", clock, {"lockstep", "realtime"});
  c.clock = service::parse_clock_mode(clock);
  root.read("profile", c.profile);
  root.read("rate_hz", c.rate_hz, {0.0, 1e5});
  if (root.has("sim")) {
    const auto s = root.child("sim");
    s.require_keys_within({"noise", "seed", "latency_s", "dropout_probability"});
    s.read_choice("noise", c.sim.noise, {"none", "ideal", "paper"});
    if (c.sim.noise == "ideal") c.sim.noise = "none";
    s.read("seed", c.sim.seed);
    s.read("latency_s", c.sim.latency_s, {0.0, 10.0});
    s.read("dropout_probability", c.sim.dropout_probability, {0.0, 1.0});
  }
  return c;
}

}  // namespace pf::mocap

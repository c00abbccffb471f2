#pragma once
#include <string>

#include "support/clock_mode.hpp"

namespace pf::mocap {

struct SimBackendConfig {
  std::string noise = "none";  // none (= ideal: exact truth incl. velocity) | paper
  uint64_t seed = 1;
  double latency_s = 0.0;            // each pose reports the truth this long ago
  double dropout_probability = 0.0;  // a frame is lost with this probability (seeded)
};

struct MocapConfig {
  std::string backend = "sim";
  service::ClockMode clock = service::ClockMode::Lockstep;
  std::string profile = "lab";  // the mocap rate defaults to this profile's position-loop rate
  double rate_hz = 0.0;         // 0: the profile's position rate
  SimBackendConfig sim;
  std::string fault;  // --fault stop|freeze|untracked@SECONDS (lockstep tests; sim backend)
};

MocapConfig load_mocap_config(const std::string& path);

}  // namespace pf::mocap

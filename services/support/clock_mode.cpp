#include "support/clock_mode.hpp"

#include <stdexcept>

namespace pf::service {

ClockMode parse_clock_mode(const std::string& text) {
  if (text == "lockstep") return ClockMode::Lockstep;
  if (text == "realtime") return ClockMode::Realtime;
  throw std::invalid_argument("clock mode '" + text + "' is not one of: lockstep, realtime");
}

const char* to_string(ClockMode mode) { return mode == ClockMode::Lockstep ? "lockstep" : "realtime"; }

std::string lockstep_node_problem(const std::string& name) {
  if (name.empty() || name.size() > 64) return "a lockstep node name has 1 to 64 characters: '" + name + "'";
  return "";
}

}  // namespace pf::service

#include "support/clock_mode.hpp"

#include <stdexcept>

namespace pf::service {

ClockMode parse_clock_mode(const std::string& text) {
  if (text == "lockstep") return ClockMode::Lockstep;
  if (text == "realtime") return ClockMode::Realtime;
  throw std::invalid_argument("clock mode '" + text + "' is not one of: lockstep, realtime");
}

const char* to_string(ClockMode mode) { return mode == ClockMode::Lockstep ? "lockstep" : "realtime"; }

}  // namespace pf::service

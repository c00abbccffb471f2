#include "support/fault.hpp"

#include <cmath>
#include <stdexcept>

namespace pf::service {

Fault parse_fault(const std::string& spec, std::initializer_list<const char*> kinds) {
  if (spec.empty()) return {};
  std::string allowed;
  for (const char* k : kinds) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
  const auto at = spec.find('@');
  const std::string kind = spec.substr(0, at);
  bool known = false;
  for (const char* k : kinds) known = known || kind == k;
  if (at == std::string::npos || !known) {
    throw std::invalid_argument("--fault '" + spec + "': expected KIND@SECONDS with KIND one of " + allowed);
  }
  double seconds = -1.0;
  try {
    std::size_t used = 0;
    seconds = std::stod(spec.substr(at + 1), &used);
    if (used != spec.size() - at - 1) seconds = -1.0;
  } catch (const std::exception&) {
  }
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > 1e6) {
    throw std::invalid_argument("--fault '" + spec +
                                "': the time after '@' must be a number of seconds >= 0");
  }
  return {kind, static_cast<uint64_t>(std::llround(seconds * 1e9))};
}

Fault parse_lockstep_fault(const std::string& spec, bool lockstep, std::initializer_list<const char*> kinds) {
  if (!spec.empty() && !lockstep) {
    throw std::invalid_argument("--fault '" + spec +
                                "' works in lockstep only (its time is simulated time); "
                                "in realtime, stop or kill the process instead");
  }
  return parse_fault(spec, kinds);
}

}  // namespace pf::service

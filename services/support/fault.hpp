#pragma once
// Fault injection for lockstep tests: a service told `--fault KIND@SECONDS` misbehaves in the
// named way from that simulated time on, deterministically (the stamp it compares is simulated).
// Kinds are the service's own: pf-plant imu-stop; pf-mocap stop, freeze, untracked; pf-setpoint
// stop; pf-controller stop (no more commands).
#include <cstdint>
#include <initializer_list>
#include <string>

namespace pf::service {

struct Fault {
  std::string kind;  // empty: no fault
  uint64_t at_ns = 0;
  bool active(uint64_t stamp_ns) const { return !kind.empty() && stamp_ns >= at_ns; }
  bool is(const char* k) const { return kind == k; }
};

// "" -> no fault; "freeze@5.5" -> {freeze, 5.5 s}. Throws std::invalid_argument naming the
// allowed kinds on anything else.
Fault parse_fault(const std::string& spec, std::initializer_list<const char*> kinds);
// Same, refusing any fault outside lockstep: its time is simulated time.
Fault parse_lockstep_fault(const std::string& spec, bool lockstep, std::initializer_list<const char*> kinds);

}  // namespace pf::service

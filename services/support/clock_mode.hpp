#pragma once
// Two ways to run the stack. lockstep: the plant is the clock; simulated time advances only when
// every lockstep peer has answered the current step, so runs are deterministic and as fast as the
// machine allows. realtime: the plant paces itself on the wall clock and never waits, as a drone.
#include <string>

namespace pf::service {

enum class ClockMode { Lockstep, Realtime };

ClockMode parse_clock_mode(const std::string& text);  // throws std::invalid_argument
const char* to_string(ClockMode mode);

// Why NAME cannot be a lockstep node name ("" when it can): 1 to 64 characters, the IDL's bound.
std::string lockstep_node_problem(const std::string& name);

// Lockstep peer names, as they appear in LockstepAck.node. The sensors' are configurable
// (lockstep_node; "mocap" and "setpoint" by default) and listed in the plant's lockstep.sensors.
// The controller acks a CONTROL phase it has no command for (its IMU input is gone).
inline constexpr const char* kControllerPeer = "controller";

}  // namespace pf::service

#pragma once
#include <variant>

#include "dds/app.hpp"
#include "setpoint/setpoint_source.hpp"
#include "support/clock_mode.hpp"
#include "support/event_queue.hpp"
#include "support/fault.hpp"

namespace pf::setpoint {

struct SetpointNodeConfig {
  service::ClockMode clock = service::ClockMode::Lockstep;
  // Re-send the current set-point this often (simulated time in lockstep), so the controller can
  // tell a silent publisher from a mission that holds still.
  double republish_period_s = 1.0;
  double rate_hz = 50.0;                   // realtime: how often the source is polled
  std::string fault;                       // --fault stop@SECONDS (lockstep tests): no set-point from then on
  std::string source_name = "mission";     // the Setpoint's source key
  int priority = 100;                      // pf::msg::SETPOINT_PRIORITY_MISSION; a joystick claims 200
  std::string lockstep_node = "setpoint";  // its ack name, listed in the plant's lockstep sensors
};

class SetpointNode {
 public:
  SetpointNode(dds::Participant& participant, uint32_t vehicle, SetpointSource& source,
               SetpointNodeConfig config);
  int run();

 private:
  void publish(const control::Reference& r, uint64_t stamp_ns);
  int run_lockstep();
  int run_realtime();

  uint32_t vehicle_;
  SetpointSource& source_;
  SetpointNodeConfig config_;
  dds::Writer<pf::msg::Setpoint> writer_;
  dds::Writer<pf::msg::LockstepAck> ack_writer_;
  dds::Reader<pf::msg::LockstepClock> clock_reader_;
  service::EventQueue<pf::msg::LockstepClock> clocks_;
  uint64_t published_ = 0;
  service::Fault fault_;
  bool fault_logged_ = false;
};

}  // namespace pf::setpoint

#pragma once
#include <variant>

#include "dds/app.hpp"
#include "setpoint/setpoint_source.hpp"
#include "support/clock_mode.hpp"
#include "support/event_queue.hpp"

namespace pf::setpoint {

struct SetpointNodeConfig {
  service::ClockMode clock = service::ClockMode::Lockstep;
  double republish_period_s = 1.0;  // realtime: re-send the current set-point this often
  double rate_hz = 50.0;            // realtime: how often the source is polled
};

class SetpointNode {
 public:
  SetpointNode(dds::Participant& participant, uint32_t vehicle, SetpointSource& source, SetpointNodeConfig config);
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
};

}  // namespace pf::setpoint

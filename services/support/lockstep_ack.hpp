#pragma once
#include "dds/app.hpp"

namespace pf::service {

// A lockstep peer's answer to the plant: "step done, I have published this many samples, and
// publish nothing before next_publish_ns" (a sensor's lookahead; the controller and recorder
// publish no sensor samples and leave it at LOOKAHEAD_ANY_STEP).
inline void send_ack(dds::Writer<pf::msg::LockstepAck>& writer, uint32_t vehicle, const char* node,
                     uint64_t step, uint64_t published,
                     uint64_t next_publish_ns = pf::msg::LOOKAHEAD_ANY_STEP) {
  pf::msg::LockstepAck a;
  a.vehicle_id(vehicle);
  a.node(node);
  a.step(step);
  a.published_count(published);
  a.next_publish_ns(next_publish_ns);
  writer.write(a);
}

// Whether a sensing clock asks this sensor (the plant asks only those whose lookahead allows a
// sample at the step).
inline bool asked(const pf::msg::LockstepClock& clock, const char* node) {
  for (const auto& name : clock.asked()) {
    if (name.to_string() == node) return true;
  }
  return false;
}

}  // namespace pf::service

#pragma once
#include "dds/app.hpp"

namespace pf::service {

// A lockstep sensor's answer to the plant: "step done, I have published this many samples".
inline void send_ack(dds::Writer<pf::msg::LockstepAck>& writer, uint32_t vehicle, const char* node, uint64_t step,
                     uint64_t published) {
  pf::msg::LockstepAck a;
  a.vehicle_id(vehicle);
  a.node(node);
  a.step(step);
  a.published_count(published);
  writer.write(a);
}

}  // namespace pf::service

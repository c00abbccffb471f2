#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "dds/app.hpp"
#include "lockstep/ack_ledger.hpp"
#include "lockstep/sensor_counts.hpp"

namespace pf::service {

// A lockstep peer's answer to the plant: "step done, I have published this many samples on
// `topic`, and publish nothing before next_publish_ns" (a sensor's lookahead; the controller and
// recorder publish no sensor samples, name no topic and leave it at LOOKAHEAD_ANY_STEP). A
// volunteer acks the steps its lookahead names without being asked; one that promises its next
// frames (promised_frames, frame_period_ns) acks only the last of them.
inline void send_ack(dds::Writer<pf::msg::LockstepAck>& writer, uint32_t vehicle, const std::string& node,
                     uint64_t step, uint64_t published,
                     uint64_t next_publish_ns = pf::msg::LOOKAHEAD_ANY_STEP, const char* topic = "",
                     bool volunteers = false, uint32_t promised_frames = 0, uint64_t frame_period_ns = 0) {
  pf::msg::LockstepAck a;
  a.vehicle_id(vehicle);
  a.node(node);
  a.step(step);
  a.published_count(published);
  a.next_publish_ns(next_publish_ns);
  a.topic(topic);
  a.volunteers(volunteers);
  a.promised_frames(promised_frames);
  a.frame_period_ns(frame_period_ns);
  writer.write(a);
}

// What the lockstep library keeps of an ack.
inline lockstep::AckLedger::Answer ledger_answer(const pf::msg::LockstepAck& a) {
  lockstep::AckLedger::Answer answer;
  answer.step = a.step();
  answer.published = a.published_count();
  answer.next_publish_ns = a.next_publish_ns();
  answer.topic = a.topic().to_string();
  answer.volunteers = a.volunteers();
  answer.promised_frames = a.promised_frames();
  answer.frame_period_ns = a.frame_period_ns();
  return answer;
}

// The clock's per-sensor counts (sensors, sensor_topics, published), as the lockstep library
// takes them. Entries beyond the shortest of the three lists are not counts of anything.
inline std::vector<lockstep::SensorCount> sensor_counts(const pf::msg::LockstepClock& clock) {
  const std::size_t n =
      std::min({clock.sensors().size(), clock.sensor_topics().size(), clock.published().size()});
  std::vector<lockstep::SensorCount> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(
        {clock.sensors()[i].to_string(), clock.sensor_topics()[i].to_string(), clock.published()[i]});
  return out;
}

// Writes the counts into the clock; the plant's sensor list holds at most 8, as the IDL does.
inline void set_sensor_counts(pf::msg::LockstepClock& clock,
                              const std::vector<lockstep::SensorCount>& counts) {
  clock.sensors().resize(counts.size());
  clock.sensor_topics().resize(counts.size());
  clock.published().resize(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    clock.sensors()[i] = counts[i].name;
    clock.sensor_topics()[i] = counts[i].topic;
    clock.published()[i] = counts[i].published;
  }
}

// Whether a sensing clock asks this sensor (the plant asks only those whose lookahead allows a
// sample at the step).
inline bool asked(const pf::msg::LockstepClock& clock, const std::string& node) {
  for (const auto& name : clock.asked()) {
    if (name.to_string() == node) return true;
  }
  return false;
}

}  // namespace pf::service

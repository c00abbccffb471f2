#pragma once
// What a lockstep clock says of its sensors: which topic each publishes on and how many samples it
// had published by its last ack. A consumer of one topic (the controller's poses, the recorder's
// channel) needs the sum over every sensor of that topic, so a second mocap or a joystick replay
// is one more entry, not a new field. No DDS: the plant, the controller, the recorder and bag
// play share it through their adapters.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pf::lockstep {

struct SensorCount {
  std::string name;   // the sensor's ack node name
  std::string topic;  // "" before its first ack: it has published nothing the clock knows of
  uint64_t published = 0;
};

// Samples due on `topic`: the sum over the sensors that publish on it.
uint64_t due_on(const std::vector<SensorCount>& sensors, std::string_view topic);

// The distinct topics of the sensors, in first-seen order, without "".
std::vector<std::string> topics_of(const std::vector<SensorCount>& sensors);

}  // namespace pf::lockstep

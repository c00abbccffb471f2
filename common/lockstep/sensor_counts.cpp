#include "lockstep/sensor_counts.hpp"

#include <algorithm>

namespace pf::lockstep {

uint64_t due_on(const std::vector<SensorCount>& sensors, std::string_view topic) {
  uint64_t sum = 0;
  for (const auto& s : sensors) {
    if (s.topic == topic) sum += s.published;
  }
  return sum;
}

std::vector<std::string> topics_of(const std::vector<SensorCount>& sensors) {
  std::vector<std::string> out;
  for (const auto& s : sensors) {
    if (!s.topic.empty() && std::find(out.begin(), out.end(), s.topic) == out.end()) out.push_back(s.topic);
  }
  return out;
}

}  // namespace pf::lockstep

#include "setpoint/setpoint_source.hpp"

namespace pf::setpoint {

std::optional<control::Reference> MissionSource::poll(uint64_t t_ns) {
  const std::size_t index = mission_.index_at(t_ns);
  if (started_ && index == index_) return std::nullopt;
  started_ = true;
  index_ = index;
  return mission_.waypoints[index_].reference;
}

std::optional<uint64_t> MissionSource::next_change_after(uint64_t t_ns) const {
  if (!started_) return t_ns + 1;
  for (const auto& w : mission_.waypoints) {
    if (w.t_ns > t_ns) return w.t_ns;
  }
  return std::nullopt;
}

}  // namespace pf::setpoint

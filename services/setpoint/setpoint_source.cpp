#include "setpoint/setpoint_source.hpp"

namespace pf::setpoint {

std::optional<control::Reference> MissionSource::poll(uint64_t t_ns) {
  const std::size_t index = mission_.index_at(t_ns);
  if (started_ && index == index_) return std::nullopt;
  started_ = true;
  index_ = index;
  return mission_.waypoints[index_].reference;
}

}  // namespace pf::setpoint

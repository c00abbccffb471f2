#pragma once
// Where set-points come from. This issue ships the mission source (time-stamped waypoints); a
// gamepad source (Linux joystick API) implements the same interface.
#include <cstdint>
#include <memory>
#include <optional>

#include "mission/mission.hpp"

namespace pf::setpoint {

class SetpointSource {
 public:
  virtual ~SetpointSource() = default;
  // The set-point in force at t_ns (time since the source started) if it differs from the last
  // one returned, else nothing.
  virtual std::optional<control::Reference> poll(uint64_t t_ns) = 0;
  // The set-point currently in force (for periodic re-publication).
  virtual const control::Reference& current() const = 0;
  // Lockstep lookahead: the earliest t > t_ns at which poll may return a set-point (nothing: never
  // again). A source that cannot tell says t_ns + 1, the next step.
  virtual std::optional<uint64_t> next_change_after(uint64_t t_ns) const { return t_ns + 1; }
};

class MissionSource final : public SetpointSource {
 public:
  explicit MissionSource(mission::Mission mission) : mission_(std::move(mission)) {}
  std::optional<control::Reference> poll(uint64_t t_ns) override;
  const control::Reference& current() const override { return mission_.waypoints[index_].reference; }
  std::optional<uint64_t> next_change_after(uint64_t t_ns) const override;

 private:
  mission::Mission mission_;
  std::size_t index_ = 0;
  bool started_ = false;
};

}  // namespace pf::setpoint

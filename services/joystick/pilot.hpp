#pragma once
// What the pilot's hands mean: sticks -> a set-point, buttons -> arming actions and take-off/land,
// and who commands (the joystick or the mission). No DDS and no clock: the service feeds it device
// events in order and calls step() at the set-point rate, so tests drive it directly.
#include <optional>
#include <string>
#include <vector>

#include "joystick/gamepad_state.hpp"
#include "joystick/js_event.hpp"
#include "joystick/mapping.hpp"
#include "joystick/rising_edge.hpp"
#include "joystick/setpoint_integrator.hpp"
#include "joystick/stick_shaping.hpp"
#include "vehicle/vehicle.hpp"

namespace pf::joystick {

enum class Owner { Joystick, Mission };
// The vehicle interface's own arming actions (values = IDL CONTROL_*, names via vehicle::to_string).
using Action = vehicle::ControlAction;
const char* to_string(Owner owner);

struct PilotConfig {
  StickLimits limits;
  Workspace workspace;
  AxisShape shape;
  double takeoff_height_m = 1.0;  // world z the take-off button climbs to
  Owner start_with = Owner::Joystick;
  // A stick moved while the mission commands takes command at once (the hand on the sticks wins).
  bool takeover_on_stick = true;
};

struct PilotStep {
  std::optional<control::Reference> setpoint;  // nothing until a start point is known
  bool claim = false;                          // the joystick commands (else the set-point is informative)
};

class JoystickPilot {
 public:
  JoystickPilot(GamepadMapping mapping, PilotConfig config);

  // Events in the order read. INIT events (the state sent right after open) set the buttons'
  // baseline, so a button held while plugging in fires nothing.
  void on_event(const JsEvent& event);
  // A device (re)opened: its sticks are ignored until every bound axis is back in the deadband.
  void on_connected();
  // The device is gone: sticks read as released, so the set-point brakes to a stop and holds.
  void on_lost();

  // Start points for taking command: the set-point the controller has in force (whoever's), or
  // else where the vehicle is.
  void set_reference_in_force(const control::Reference& reference);
  void set_vehicle_pose(const Eigen::Vector3d& position, double yaw);

  PilotStep step(double dt);

  std::vector<Action> take_actions();
  std::vector<std::string> take_notices();  // for the log, once each

  Owner owner() const { return owner_; }
  bool connected() const { return connected_; }
  bool sticks_enabled() const { return sticks_enabled_; }
  const GamepadState& state() const { return state_; }
  const GamepadMapping& mapping() const { return mapping_; }
  StickCommand sticks() const;  // shaped, zero while not connected or not centred

 private:
  void on_button(Button button);
  bool take_command(const char* why);
  std::optional<control::Reference> start_point() const;
  bool centred() const;

  GamepadMapping mapping_;
  PilotConfig config_;
  SetpointIntegrator integrator_;
  GamepadState state_;
  std::array<bool, kMaxAxes> axis_seen_{};  // reported since the device was (re)opened
  std::array<RisingEdge, kButtonCount> edges_{};
  Owner owner_;
  bool started_ = false;  // the integrator has a start point
  bool connected_ = false;
  bool sticks_enabled_ = false;
  std::optional<control::Reference> reference_in_force_;
  std::optional<control::Reference> pose_;
  std::vector<Action> actions_;
  std::vector<std::string> notices_;
};

}  // namespace pf::joystick

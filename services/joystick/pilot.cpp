#include "joystick/pilot.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace pf::joystick {
namespace {
std::string where(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return text;
}
}  // namespace

const char* to_string(Owner owner) { return owner == Owner::Joystick ? "joystick" : "mission"; }

JoystickPilot::JoystickPilot(GamepadMapping mapping, PilotConfig config)
    : mapping_(std::move(mapping)),
      config_(config),
      integrator_(config.limits, config.workspace),
      owner_(config.start_with) {}

void JoystickPilot::on_event(const JsEvent& event) {
  if (!state_.apply(event)) return;
  if (event.is_axis()) axis_seen_[event.number] = true;
  if (!event.is_button()) return;
  for (std::size_t b = 0; b < kButtonCount; ++b) {
    if (mapping_.buttons[b] != event.number) continue;
    const bool pressed = event.value != 0;
    if (event.is_init()) {
      edges_[b].reset(pressed);
    } else if (edges_[b].update(pressed)) {
      on_button(static_cast<Button>(b));
    }
  }
}

void JoystickPilot::on_connected() {
  connected_ = true;
  sticks_enabled_ = false;
  // A fresh device starts from what it reports, not from what the last one left behind.
  state_ = GamepadState{};
  axis_seen_.fill(false);
  for (auto& e : edges_) e = RisingEdge{};
}

void JoystickPilot::on_lost() {
  connected_ = false;
  sticks_enabled_ = false;
}

void JoystickPilot::set_reference_in_force(const control::Reference& reference) {
  reference_in_force_ = reference;
}

void JoystickPilot::set_vehicle_pose(const Eigen::Vector3d& position, double yaw) {
  control::Reference r;
  r.position = position;
  r.yaw = yaw;
  pose_ = r;
}

std::optional<control::Reference> JoystickPilot::start_point() const {
  return reference_in_force_ ? reference_in_force_ : pose_;
}

bool JoystickPilot::take_command(const char* why) {
  if (owner_ == Owner::Joystick && started_) return true;
  const auto start = start_point();
  if (!start) {
    notices_.push_back(std::string("cannot take command (") + why + "): no set-point or pose known yet");
    return false;
  }
  integrator_.reset(start->position, start->yaw);
  if (!started_ && owner_ == Owner::Joystick)
    notices_.push_back(std::string("joystick commands from ") + where(integrator_.current().position));
  started_ = true;
  if (owner_ != Owner::Joystick)
    notices_.push_back(std::string("joystick takes command (") + why + ") at " +
                       where(integrator_.current().position));
  owner_ = Owner::Joystick;
  return true;
}

void JoystickPilot::on_button(Button button) {
  switch (button) {
    case Button::Arm:
      actions_.push_back(Action::Arm);
      break;
    case Button::Disarm:
      actions_.push_back(Action::Disarm);
      break;
    case Button::Kill:
      actions_.push_back(Action::Kill);
      break;
    case Button::Takeoff:
      if (take_command("take-off")) {
        integrator_.set_height_target(config_.takeoff_height_m);
        notices_.push_back("take-off to z = " + std::to_string(config_.takeoff_height_m) + " m");
      }
      break;
    case Button::Land:
      if (take_command("land")) {
        integrator_.set_height_target(config_.workspace.min.z());
        notices_.push_back("landing at z = " + std::to_string(config_.workspace.min.z()) + " m");
      }
      break;
    case Button::Source:
      if (owner_ == Owner::Joystick) {
        owner_ = Owner::Mission;
        notices_.push_back("command given back to the mission at " + where(integrator_.current().position));
      } else {
        take_command("source button");
      }
      break;
  }
}

bool JoystickPilot::centred() const {
  for (std::size_t a = 0; a < kAxisCount; ++a) {
    const int index = mapping_.axes[a].index;
    if (index < 0) continue;
    // Not yet reported is not centred: the state sent on open may arrive over several reads.
    if (!axis_seen_[static_cast<std::size_t>(index)]) return false;
    if (std::abs(mapping_.axis(state_, static_cast<Axis>(a))) > config_.shape.deadband) return false;
  }
  return true;
}

StickCommand JoystickPilot::sticks() const {
  if (!connected_ || !sticks_enabled_) return {};
  auto s = [&](Axis a) { return shape(mapping_.axis(state_, a), config_.shape); };
  return {s(Axis::Forward), s(Axis::Left), s(Axis::Up), s(Axis::Yaw)};
}

PilotStep JoystickPilot::step(double dt) {
  if (connected_ && !sticks_enabled_ && centred()) {
    sticks_enabled_ = true;
    notices_.push_back("sticks centred: enabled");
  }
  const StickCommand command = sticks();
  const bool moved = command.forward != 0 || command.left != 0 || command.up != 0 || command.yaw != 0;
  if (owner_ == Owner::Mission && moved && config_.takeover_on_stick) take_command("stick moved");
  // Quietly until there is somewhere to start from: the first pose or set-point is a moment away.
  if (owner_ == Owner::Joystick && !started_ && start_point()) take_command("start");
  PilotStep out;
  if (owner_ == Owner::Joystick && started_) {
    out.setpoint = integrator_.step(command, dt);
    out.claim = true;
  } else {
    out.setpoint = reference_in_force_;
  }
  return out;
}

std::vector<Action> JoystickPilot::take_actions() { return std::exchange(actions_, {}); }
std::vector<std::string> JoystickPilot::take_notices() { return std::exchange(notices_, {}); }

}  // namespace pf::joystick

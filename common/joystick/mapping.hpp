#pragma once
// Which axis and button of one gamepad model does what. The indices depend on the kernel driver
// (hid-sony, xpad, ...) and can change between kernel versions, so they live in a YAML file
// checked with `jstest`, never in code. Shipped: common/joystick/mappings/NAME.yaml.
//
// Sign conventions of the functions (after inversion), all in [-1, 1]:
//   forward  + : stick pushed away from the pilot; the vehicle moves along its heading (FLU body x)
//   left     + : the vehicle moves to its left (FLU body y)
//   up       + : climb (world z up, ENU)
//   yaw      + : counter-clockwise seen from above (positive yaw rate, ENU)
// Gamepad drivers report a stick pushed up (away) as negative and pushed right as positive, so
// a typical mapping inverts all four.
//
// File format:
//   name: dualshock3                       # optional, defaults to the file stem
//   axes:
//     forward: {index: 4, invert: true}    # index 0..31, invert optional (false)
//   buttons: {arm: 9, disarm: 8, kill: 1}  # index 0..63
// A function left out is unbound (axis 0, button never pressed); the consumer decides which it
// cannot do without.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "joystick/gamepad_state.hpp"

namespace pf::joystick {

// YAML names: forward, left, up, yaw; arm, disarm, kill, takeoff, land, source.
enum class Axis { Forward, Left, Up, Yaw };
enum class Button { Arm, Disarm, Kill, Takeoff, Land, Source };
inline constexpr std::size_t kAxisCount = 4, kButtonCount = 6;

struct AxisBinding {
  int index = -1;  // -1: unbound
  bool invert = false;
};

struct GamepadMapping {
  std::string name;
  std::array<AxisBinding, kAxisCount> axes{};
  std::array<int, kButtonCount> buttons = filled_buttons();  // -1: unbound

  // Normalised to [-1, 1] (value / 32767, clamped), inversion applied; 0 when unbound or not yet seen.
  double axis(const GamepadState& s, Axis a) const;
  bool pressed(const GamepadState& s, Button b) const;  // false when unbound or not yet seen

  AxisBinding& binding(Axis a) { return axes[static_cast<std::size_t>(a)]; }
  const AxisBinding& binding(Axis a) const { return axes[static_cast<std::size_t>(a)]; }
  int& button_index(Button b) { return buttons[static_cast<std::size_t>(b)]; }
  int button_index(Button b) const { return buttons[static_cast<std::size_t>(b)]; }

 private:
  static constexpr std::array<int, kButtonCount> filled_buttons() {
    std::array<int, kButtonCount> a{};
    a.fill(-1);
    return a;
  }
};

const char* to_string(Axis a);
const char* to_string(Button b);

// Refuse, with file and key path (config::ConfigError): unknown keys, unknown function names,
// indices out of range or not integers, one index bound to two functions.
GamepadMapping parse_mapping(const std::string& yaml_text, const std::string& file_label);
GamepadMapping load_mapping_file(const std::string& path);
GamepadMapping load_mapping(const std::string& name_or_path);  // shipped name (e.g. "dualshock3") or a path
std::vector<std::string> shipped_mappings();                   // the names load_mapping accepts, sorted

}  // namespace pf::joystick

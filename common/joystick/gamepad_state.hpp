#pragma once
// The last value of every axis and button seen on one gamepad. The joystick API reports changes
// only (plus INIT events after open), so this is what a consumer samples.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "joystick/js_event.hpp"

namespace pf::joystick {

inline constexpr std::size_t kMaxAxes = 32, kMaxButtons = 64;  // the IDL's JoystickRaw bounds

struct GamepadState {
  std::vector<int16_t> axes;  // index = axis number; 0 until seen
  std::vector<bool> buttons;  // index = button number; released until seen

  // Grows the vectors as needed; false (state unchanged) for a number beyond the bounds or an
  // event that is neither axis nor button.
  bool apply(const JsEvent& e);
  // Forget everything, e.g. when the device is lost: stale values must not outlive it.
  void clear();
};

}  // namespace pf::joystick

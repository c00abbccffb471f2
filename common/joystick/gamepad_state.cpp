#include "joystick/gamepad_state.hpp"

namespace pf::joystick {

bool GamepadState::apply(const JsEvent& e) {
  const std::size_t n = e.number;
  if (e.is_axis()) {
    if (n >= kMaxAxes) return false;
    if (axes.size() <= n) axes.resize(n + 1, 0);
    axes[n] = e.value;
    return true;
  }
  if (e.is_button()) {
    if (n >= kMaxButtons) return false;
    if (buttons.size() <= n) buttons.resize(n + 1, false);
    buttons[n] = e.value != 0;
    return true;
  }
  return false;
}

void GamepadState::clear() {
  axes.clear();
  buttons.clear();
}

}  // namespace pf::joystick

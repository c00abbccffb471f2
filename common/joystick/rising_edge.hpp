#pragma once
// A button acts once per press, on its release->pressed transition, however long it is held.
#include <optional>

namespace pf::joystick {

class RisingEdge {
 public:
  // True on a released->pressed transition. The first observation only sets the baseline: a
  // button already held when it is first seen has not been pressed "now".
  bool update(bool pressed) {
    const bool edge = last_.has_value() && !*last_ && pressed;
    last_ = pressed;
    return edge;
  }
  // New baseline, no edge: used after (re)connect so a button held while plugging in does not fire.
  void reset(bool pressed) { last_ = pressed; }
  // Back to "not yet seen": the next update() is a baseline again.
  void forget() { last_.reset(); }

 private:
  std::optional<bool> last_;
};

}  // namespace pf::joystick

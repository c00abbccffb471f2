#pragma once
// A scripted stick session (a fixture for tests, or a demo): timed connects, disconnects, stick
// moves and button presses by function name, compiled to the raw values a gamepad would send.
// The bytes on the wire are written by the emulator itself (see fifo_gamepad.hpp), not by the
// reader's code, so a misreading of the record layout on one side cannot cancel out.
#include <cstdint>
#include <string>
#include <vector>

#include "joystick/mapping.hpp"

namespace pf::joystick_emulate {

struct ScriptStep {
  enum class Kind { Connect, Disconnect, Axis, Button };
  double t_s = 0.0;  // from the start of the session
  Kind kind = Kind::Axis;
  uint8_t number = 0;  // axis or button index
  int16_t value = 0;   // raw: -32767..32767, or 0/1
  std::string text;    // for the progress lines
};

struct StickScript {
  std::string mapping_name;
  int axes = 8;  // how many axes and buttons the emulated pad reports on connect
  int buttons = 17;
  std::vector<ScriptStep> steps;  // in time order
  double end_s = 0.0;             // the last step's time
};

// YAML:
//   mapping: dualshock3          # names below are its functions (forward, left, up, yaw; arm, ...)
//   press_s: 0.1                 # how long a `press` holds the button down
//   events:
//     - {t: 0.0, connect: true}                # opens the FIFO and sends the current state (INIT)
//     - {t: 1.0, press: arm}                   # down now, up press_s later
//     - {t: 2.0, hold: kill} / {t: 2.5, release: kill}
//     - {t: 3.0, axis: forward, value: 0.6}    # as the pilot reads it, inversion applied: [-1, 1]
//     - {t: 4.0, disconnect: true}
// A stick moved or a button pressed while disconnected changes the pad's state only: it arrives
// with the INIT records of the next connect, as a real pad's would.
// Refuses, with the file and key: unknown keys, unknown function names, times that decrease,
// values outside [-1, 1].
StickScript parse_stick_script(const std::string& yaml_text, const std::string& file_label,
                               const std::string& mapping_override = "");
StickScript load_stick_script(const std::string& path, const std::string& mapping_override = "");

}  // namespace pf::joystick_emulate

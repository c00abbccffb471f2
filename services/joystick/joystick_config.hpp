#pragma once
// pf-joystick's configuration file (services/joystick/joystick.yaml documents every key).
#include <string>

#include "joystick/pilot.hpp"

namespace pf::joystick {

struct JoystickServiceConfig {
  std::string device = "auto";  // a path (/dev/input/js0, a FIFO) or auto: the first /dev/input/jsN
  std::string mapping = "dualshock3";
  double rate_hz = 50.0;            // set-points per second
  double reconnect_period_s = 0.5;  // how often a missing device is looked for
  // The joystick API reports changes only, so a pad held still is silent: 0 never calls silence a
  // loss. A pad whose driver repeats its state can set a limit here.
  double silence_timeout_s = 0.0;
  int priority = 200;  // the set-point claim (a mission claims 100)
  PilotConfig pilot;
};

// Empty path: the defaults. Refuses unknown keys and bad values with the file and key path.
JoystickServiceConfig load_joystick_config(const std::string& path);
JoystickServiceConfig parse_joystick_config(const std::string& yaml_text, const std::string& label);

}  // namespace pf::joystick

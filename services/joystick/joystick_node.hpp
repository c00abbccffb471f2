#pragma once
// pf-joystick's DDS shell: device events in, JoystickRaw on every change, set-points at a fixed
// rate, ARM/DISARM/KILL on pf/vehicle/control; device loss and reconnection with its health.
// Realtime only: a hand on a gamepad lives on the wall clock.
#include <mutex>
#include <optional>

#include "dds/app.hpp"
#include "joystick/joystick_config.hpp"
#include "joystick/js_device.hpp"
#include "joystick/pilot.hpp"

namespace pf::joystick {

class JoystickNode {
 public:
  JoystickNode(dds::Participant& participant, uint32_t vehicle, InputDevice& device, JoystickPilot& pilot,
               const JoystickServiceConfig& config, dds::HealthPublisher& health);
  int run();

 private:
  void try_open(uint64_t now_ns);
  void read_device(std::chrono::milliseconds timeout, uint64_t now_ns);
  void lose_device(const std::string& why);
  void tick(double dt);
  void publish_raw();
  void send(Action action);

  uint32_t vehicle_;
  InputDevice& device_;
  JoystickPilot& pilot_;
  JoystickServiceConfig config_;
  dds::HealthPublisher& health_;
  dds::Writer<pf::msg::Setpoint> setpoint_writer_;
  dds::Writer<pf::msg::JoystickRaw> raw_writer_;
  dds::Writer<pf::msg::VehicleControl> control_writer_;
  dds::Reader<pf::msg::MocapPose> pose_reader_;
  dds::Reader<pf::msg::ControllerStatus> status_reader_;

  std::mutex inputs_mutex_;  // the DDS callbacks fill these, the loop reads them
  std::optional<pf::msg::MocapPose> pose_;
  std::optional<pf::msg::ControllerStatus> status_;

  bool ever_connected_ = false;
  std::string open_error_logged_;
  uint64_t next_open_ns_ = 0;
  uint64_t last_event_ns_ = 0;
  uint64_t setpoints_sent_ = 0, controls_sent_ = 0;
  std::vector<JsEvent> events_;
  Owner owner_logged_;
};

}  // namespace pf::joystick

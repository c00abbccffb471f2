#pragma once
// pf-controller's DDS shell: attitude loop on each IMU sample, position loop on each mocap
// sample. In lockstep it answers each control phase once it holds exactly the inputs of that
// step (the counts in the clock sample say how many), so every run computes the same bits.
#include <deque>
#include <variant>

#include "controller/controller_core.hpp"
#include "dds/app.hpp"
#include "support/clock_mode.hpp"
#include "support/event_queue.hpp"

namespace pf::controller {

class ControllerNode {
 public:
  ControllerNode(dds::Participant& participant, uint32_t vehicle, const control::ControllerProfile& profile,
                 service::ClockMode clock);
  int run();

 private:
  using Event = std::variant<pf::msg::MocapPose, pf::msg::ImuState, pf::msg::Setpoint, pf::msg::LockstepClock>;
  void handle_setpoint(const pf::msg::Setpoint& s);
  void handle_pose(const pf::msg::MocapPose& p);
  void handle_imu(const pf::msg::ImuState& imu);
  bool try_answer_control();

  uint32_t vehicle_;
  service::ClockMode clock_;
  ControllerCore core_;
  service::EventQueue<Event> events_;
  dds::Writer<pf::msg::ActuatorCommand> command_writer_;
  dds::Writer<pf::msg::ControllerStatus> status_writer_;
  dds::Reader<pf::msg::MocapPose> pose_reader_;
  dds::Reader<pf::msg::ImuState> imu_reader_;
  dds::Reader<pf::msg::Setpoint> setpoint_reader_;
  dds::Reader<pf::msg::LockstepClock> clock_reader_;

  // Lockstep: inputs held until the control phase that they belong to.
  std::deque<pf::msg::Setpoint> pending_setpoints_;
  std::deque<pf::msg::MocapPose> pending_poses_;
  std::deque<pf::msg::ImuState> pending_imu_;
  uint64_t setpoints_received_ = 0, poses_received_ = 0;
  std::optional<pf::msg::LockstepClock> pending_control_;
  std::optional<pf::msg::ActuatorCommand> last_command_;
  uint64_t commands_sent_ = 0;
};

}  // namespace pf::controller

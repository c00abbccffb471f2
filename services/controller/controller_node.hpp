#pragma once
// pf-controller's DDS shell around ControllerCore: attitude loop on each IMU sample, position
// loop on each mocap sample, ARM/DISARM/KILL from pf/vehicle/control, and the watchdog's clock.
// In lockstep it answers each control phase once it holds exactly the inputs of that step (the
// counts in the clock sample say how many), so every run computes the same bits; its clock is
// then simulated time, so a fault is detected at the same step in every run.
#include <array>
#include <deque>

#include "controller/controller_core.hpp"
#include "controller/setpoint_mux.hpp"
#include "dds/app.hpp"
#include "lockstep/ack_ledger.hpp"
#include "support/clock_mode.hpp"
#include "support/fault.hpp"
#include "support/inline_dispatch.hpp"

namespace pf::controller {

struct ControllerNodeConfig {
  service::ClockMode clock = service::ClockMode::Lockstep;
  FailsafeConfig failsafe;
  bool arm_at_start = true;  // lockstep: armed the first time its inputs are ready
  std::string fault;         // --fault stop@SECONDS (lockstep tests): no command from then on
  HandoverLimits handover;   // between set-point sources
};

// Realtime defaults of the watchdog when the config leaves a timeout at 0 (lockstep: 2.5 periods).
inline constexpr double kRealtimePoseTimeoutS = 0.1;
inline constexpr double kRealtimeImuTimeoutS = 0.05;
FailsafeConfig with_clock_defaults(FailsafeConfig failsafe, bool lockstep);

class ControllerNode {
 public:
  ControllerNode(dds::Participant& participant, uint32_t vehicle, const control::ControllerProfile& profile,
                 const ControllerNodeConfig& config, dds::HealthPublisher& health);
  ~ControllerNode() { dispatch_.close(); }
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;
  int run();

 private:
  // Handles one sample on the DDS thread that delivered it (see InlineDispatch), then, in
  // lockstep, answers the step if that sample completed it.
  template <class Msg>
  void deliver(const Msg& m);
  void on_sample(const pf::msg::Setpoint& s, uint64_t now_ns);
  void on_sample(const pf::msg::MocapPose& p, uint64_t now_ns);
  void on_sample(const pf::msg::ImuState& imu, uint64_t now_ns);
  void on_sample(const pf::msg::VehicleControl& c, uint64_t now_ns);
  void on_sample(const pf::msg::LockstepAck& a, uint64_t now_ns);
  void on_sample(const pf::msg::LockstepClock& clock, uint64_t now_ns);
  // The controller reads pf/lockstep/ack too, so its own acks leave after the handler (see
  // InlineDispatch): queued here, sent by deliver().
  void queue_ack(uint64_t step);
  int run_realtime_watchdog();
  void handle_setpoint(const pf::msg::Setpoint& s, uint64_t now_ns);
  void handle_pose(const pf::msg::MocapPose& p, uint64_t now_ns);
  // Returns whether a command was sent.
  bool handle_imu(const pf::msg::ImuState& imu, uint64_t now_ns);
  void handle_control(const pf::msg::VehicleControl& c, uint64_t now_ns);
  void check(uint64_t now_ns);
  void publish_status(uint64_t stamp_ns, uint64_t now_ns);
  void on_mode_change(uint64_t now_ns);
  // Forwards the mux's set-point to the core when it has news (a sample of the owner, a slew step).
  void apply_setpoint_mux(uint64_t now_ns);
  bool try_answer_control();
  bool try_answer_quiet();
  void answer_step(uint64_t step, uint64_t now_ns);
  // Whether the poses and set-points the sensors count (summed per topic) and imu_due IMU samples are here.
  bool inputs_held(const std::vector<lockstep::SensorCount>& sensors, uint64_t imu_due) const;
  // `counts` with the volunteers' entries for this step (AckLedger::with_volunteers), or, while a
  // volunteer's ack of it trails the pose it sent first, the counts that pose completes; nullopt
  // while neither tells.
  std::optional<std::vector<lockstep::SensorCount>> with_volunteers(std::vector<lockstep::SensorCount> counts,
                                                                    uint64_t step, uint64_t stamp_ns,
                                                                    uint64_t imu_due);

  uint32_t vehicle_;
  ControllerNodeConfig config_;
  bool lockstep_;
  service::Fault fault_;
  ControllerCore core_;
  SetpointMux mux_;
  uint64_t mux_applied_version_ = 0;
  std::optional<std::string> mux_owner_logged_;
  std::string setpoint_source_;  // handle_setpoint's, the sample's source name
  dds::HealthPublisher& health_;
  service::InlineDispatch dispatch_;
  dds::Writer<pf::msg::ActuatorCommand> command_writer_;
  dds::Writer<pf::msg::ControllerStatus> status_writer_;
  dds::Writer<pf::msg::LockstepAck> ack_writer_;
  dds::Reader<pf::msg::MocapPose> pose_reader_;
  dds::Reader<pf::msg::ImuState> imu_reader_;
  dds::Reader<pf::msg::Setpoint> setpoint_reader_;
  dds::Reader<pf::msg::LockstepClock> clock_reader_;
  // Lockstep: the sensors' acks, which say how many inputs a sensing step holds.
  dds::Reader<pf::msg::LockstepAck> sensor_ack_reader_;
  lockstep::AckLedger sensor_acks_;
  // The plant's lockstep sensors, from its clock; unset until then or when the plant runs without
  // lookahead (then only clocks are answered).
  std::optional<std::vector<std::string>> lockstep_sensors_;
  dds::Reader<pf::msg::VehicleControl> control_reader_;

  // Lockstep: inputs held until the control phase that they belong to.
  std::deque<pf::msg::Setpoint> pending_setpoints_;
  std::deque<pf::msg::MocapPose> pending_poses_;
  std::deque<pf::msg::ImuState> pending_imu_;
  uint64_t setpoints_received_ = 0, poses_received_ = 0, imu_received_ = 0;
  std::optional<pf::msg::LockstepClock> pending_control_;
  std::optional<pf::msg::ActuatorCommand> last_command_;
  std::optional<uint64_t> last_answered_step_;
  uint64_t last_answered_stamp_ = 0;
  uint64_t answered_before_ack_ = 0;  // for the run's summary
  uint64_t commands_sent_ = 0;
  uint64_t imu_steps_ = 0;
  uint64_t last_imu_stamp_ns_ = 0;
  std::optional<uint64_t>
      status_due_stamp_;  // lockstep: a position-loop status to publish after the IMU step
  Mode last_mode_ = Mode::Idle;
  std::string last_reason_;
  bool last_pose_late_ = false;
  bool fault_logged_ = false;
  struct OutgoingAck {
    uint64_t step = 0;
    uint64_t commands_sent = 0;
  };
  std::array<OutgoingAck, 4> acks_out_{};
  std::size_t acks_out_count_ = 0;
};

}  // namespace pf::controller

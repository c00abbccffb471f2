#pragma once
// pf-plant's DDS shell around the simulator backend of the vehicle interface (sim::SimVehicle):
// commands and ARM/DISARM/KILL go through the vehicle base's checks, the plant publishes what a
// drone bridge would (IMU, vehicle status) plus the truth, and in lockstep it is the clock.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <optional>

#include "dds/app.hpp"
#include "lockstep/ack_ledger.hpp"
#include "plant/plant_config.hpp"
#include "sim/command_latency.hpp"
#include "sim/sim_vehicle.hpp"
#include "support/fault.hpp"
#include "support/peer_tracker.hpp"

namespace pf::plant {

class PlantNode {
 public:
  PlantNode(const PlantConfig& config, const dds::CommonOptions& common, const sim::LoopTiming& timing);
  // DDS callbacks capture this object: stop them before any member is destroyed.
  ~PlantNode() { participant_.close(); }
  int run();

 private:
  int run_lockstep();
  int run_realtime();
  // `sensing`: some lockstep sensor answers this step; its truth goes to kLockstepTruth too.
  void publish_state(uint64_t step, bool sensing = false);
  void publish_imu(uint64_t step);
  pf::msg::SimTruth truth_message(uint64_t step) const;
  void publish_status(uint64_t now_ns, bool force);
  Eigen::Vector3d specific_force_body(uint64_t step, const sim::RigidBodyState& state);
  // With mutex_ held.
  void publish_clock(uint64_t step, uint8_t phase, const std::vector<std::string>& asked = {});
  // One step of the vehicle over its period: staleness timer, physics, divergence, touchdowns.
  void step_vehicle(uint64_t step);
  void on_control(const pf::msg::VehicleControl& control);
  // Lockstep waits: re-send the current clock sample while waiting, so a peer that matched late
  // (or a lost sample) cannot stall the run; give up after step_timeout_s.
  // `answered` and `who` run with mutex_ held.
  bool wait_answered(uint64_t step, const std::function<bool()>& answered,
                     const std::function<std::string()>& who, bool resend_clock = true);
  // The sensors that may publish at this step (all without lookahead): they get a sensing round.
  // With mutex_ held.
  std::vector<std::string> sensors_to_ask(uint64_t stamp_ns) const;
  // Until every listed peer is READY; false on a stop request, throws after start_timeout_s.
  bool wait_for_peers(const std::vector<std::string>& nodes, const char* mode);
  bool wait_for_acks(uint64_t step, const std::vector<std::string>& nodes, bool resend_clock = true);

  // Lockstep: the run in flight. Whichever thread brings the last answer a step waits for (a DDS
  // thread, with the command or an ack) flies that step and sends the next one out. Handing it
  // to the main thread instead cost a context switch and a futex pair per step on the critical
  // path. The main thread only re-sends a clock nobody answers and enforces the step timeout.
  struct LockstepRun {
    bool active = false;
    uint64_t steps = 0;
    uint64_t window = 0;     // recorder window in steps, 0 without a recorder to wait for
    uint64_t step = 0;       // in flight, or the next to go out
    bool in_flight = false;  // its state (and clock, if any) is out, its answers awaited
    bool clock_sent = false;
    std::vector<std::string> asked;  // the sensors asked at this step
    bool sensing = false;            // some sensor answers it: asked, or a volunteer
    std::chrono::steady_clock::time_point progress_at;
    uint64_t last_report = 0;
    std::chrono::steady_clock::time_point started_at;  // of the step in flight
    // Wall time spent on steps with a sensing round and on the others, for the run's summary:
    // where a lockstep step's time goes.
    std::chrono::nanoseconds sensing_wall{0}, control_wall{0};
    uint64_t sensing_steps = 0;
    std::exception_ptr error;  // thrown on a DDS thread, rethrown by run_lockstep
  };
  // All with mutex_ held. advance_lockstep goes as far as the answers in allow and never throws.
  void advance_lockstep();
  bool start_step();                  // false while the recorder window holds the step back
  bool command_answers_step() const;  // the controller's latest command is for the step in flight
  bool step_answered() const;
  bool volunteer_awaited() const;          // some volunteer's ack of the step in flight is due
  std::string awaited_volunteers() const;  // which, for the timeout's message
  // The controller answers each step with its command, or (when it has none, e.g. its IMU input
  // is gone) with an ack; the command goes to the vehicle, then the vehicle flies the step.
  void finish_step();
  std::string lockstep_waits_for() const;  // who and which step, for the timeout's message

  PlantConfig config_;
  dds::CommonOptions common_;
  sim::LoopTiming timing_;
  service::Fault fault_;
  dds::QosSet qos_;
  sim::SimVehicle vehicle_;
  sim::ImuMeasurementModel imu_model_;
  dds::Participant participant_;
  dds::HealthPublisher health_;
  service::PeerTracker peers_;
  dds::Writer<pf::msg::SimTruth> truth_writer_;
  dds::Writer<pf::msg::SimTruth> sensing_truth_writer_;  // lockstep only
  dds::Writer<pf::msg::ImuState> imu_writer_;
  dds::Writer<pf::msg::VehicleStatus> status_writer_;
  dds::Writer<pf::msg::LockstepClock> clock_writer_;
  dds::Reader<pf::msg::ActuatorCommand> command_reader_;
  dds::Reader<pf::msg::LockstepAck> ack_reader_;
  dds::Reader<pf::msg::VehicleControl> control_reader_;

  pf::msg::LockstepClock clock_msg_;
  // The vehicle clock as DDS callbacks see it: the stamp of the step being flown.
  std::atomic<uint64_t> vehicle_now_ns_{0};

  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<vehicle::Command> latest_command_;  // lockstep: handed to the vehicle by the loop
  lockstep::AckLedger acks_;
  uint64_t sense_rounds_ = 0;
  LockstepRun run_;

  // Realtime: IMU published -> command received, as this vehicle sees it.
  sim::CommandLatency latency_;
  void report_latency() const;

  uint64_t imu_published_ = 0;
  uint64_t commands_for_steps_ = 0;  // lockstep: commands received for earlier steps
  uint64_t statuses_published_ = 0;
  vehicle::VehicleStatus status_buffer_;  // publish_status's, on the vehicle loop
  uint64_t last_status_version_ = UINT64_MAX;
  uint64_t last_status_ns_ = 0;
  vehicle::Arming last_arming_ = vehicle::Arming::Disarmed;
  bool arm_pending_ = false;
  bool imu_fault_logged_ = false;
  bool sensing_truth_skipped_ = false;                // the step in flight's copy found no reader
  bool imu_sent_ = false;                             // the IMU sample of the step in flight went out
  std::optional<Eigen::Vector3d> previous_velocity_;  // truth of the last IMU sample
};

}  // namespace pf::plant

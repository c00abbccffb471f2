#pragma once
// pf-plant's DDS shell: publishes what a drone bridge would (IMU) plus the truth, applies the
// latest command, and in lockstep mode is the clock of the whole stack.
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>

#include "dds/app.hpp"
#include "plant/plant_config.hpp"
#include "support/peer_tracker.hpp"

namespace pf::plant {

class PlantNode {
 public:
  PlantNode(const PlantConfig& config, const dds::CommonOptions& common, const sim::LoopTiming& timing);
  // DDS callbacks capture this object: stop them before any member is destroyed.
  ~PlantNode() { participant_.close(); }
  int run();

 private:
  struct Command {
    uint64_t state_stamp_ns = 0;
    uint64_t received_mono_ns = 0;
    sim::ActuatorInput input;
  };

  int run_lockstep();
  int run_realtime();
  void publish_state(uint64_t step, const sim::ActuatorInput& applied);
  void publish_clock(uint64_t step, uint8_t phase);
  // Lockstep waits: re-send the current clock sample while waiting, so a peer that matched late
  // (or a lost sample) cannot stall the run; give up after step_timeout_s.
  // `answered` and `who` run with mutex_ held.
  bool wait_answered(const std::function<bool()>& answered, const std::function<std::string()>& who,
                     bool resend_clock = true);
  bool wait_for_acks(uint64_t step, const std::vector<std::string>& nodes, bool resend_clock = true);
  std::optional<sim::ActuatorInput> wait_for_command(uint64_t step);

  PlantConfig config_;
  dds::CommonOptions common_;
  sim::LoopTiming timing_;
  dds::Participant participant_;
  dds::HealthPublisher health_;
  service::PeerTracker peers_;
  dds::Writer<pf::msg::SimTruth> truth_writer_;
  dds::Writer<pf::msg::ImuState> imu_writer_;
  dds::Writer<pf::msg::LockstepClock> clock_writer_;
  dds::Reader<pf::msg::ActuatorCommand> command_reader_;
  dds::Reader<pf::msg::LockstepAck> ack_reader_;

  sim::RigidBodyState state_;
  sim::ImuMeasurementModel imu_model_;
  pf::msg::LockstepClock clock_msg_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Command> latest_command_;
  std::map<std::string, std::pair<uint64_t, uint64_t>> acks_;  // node -> (step, published_count)
  uint64_t commands_received_ = 0;
};

}  // namespace pf::plant

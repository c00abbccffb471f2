#pragma once
// PX4's offboard rules as the bridge must play them (BRIDGES.md 1.6-1.7), free of DDS and of
// any clock: every call takes `now_ns` (the bridge's CLOCK_REALTIME, the clock PX4's stamps are
// synchronised to).
//  - The heartbeat (OffboardControlMode{thrust_and_torque}) streams from the start, well above
//    PX4's 2 Hz, so OFFBOARD is available when asked for.
//  - OFFBOARD and ARM are requested only after an explicit passiflight ARM, mode first, each
//    checked against PX4's ack and retried a bounded number of times; a refusal ends the attempt
//    with PX4's reason.
//  - Thrust and torque may flow only while PX4 itself reports armed and in OFFBOARD: PX4 writes
//    DDS setpoints into uORB in every mode, so publishing them outside OFFBOARD would fight its
//    own controllers.
//  - Commands from passiflight lost: setpoints stop and PX4 is asked for the configured failsafe;
//    if it does not accept, the heartbeat stops so PX4's own offboard-loss failsafe (COM_OF_LOSS_T)
//    takes over. Leaving OFFBOARD for any reason is final until the next passiflight ARM.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace pf::px4 {

enum class FailsafeAction { Land, Hold, Terminate };
// "land" | "hold" | "terminate"; throws std::invalid_argument otherwise.
FailsafeAction parse_failsafe_action(const std::string& text);
const char* to_string(FailsafeAction action);

struct SupervisorConfig {
  double heartbeat_period_s = 0.05;  // 20 Hz
  double warmup_s = 0.5;             // heartbeat streamed this long before OFFBOARD is requested
  double ack_timeout_s = 0.5;        // per attempt
  int command_attempts = 3;
  double entry_timeout_s = 2.0;     // both acks in: PX4 must report armed + OFFBOARD within this
  double px4_silent_after_s = 1.0;  // no vehicle_status for this long: the link to PX4 is lost
  FailsafeAction failsafe = FailsafeAction::Land;
};

struct Px4Status {
  uint8_t arming_state = 0;
  uint8_t nav_state = 0;
  bool failsafe = false;
  bool preflight_checks_pass = false;
};

struct Px4Command {
  uint32_t command = 0;
  float param1 = 0.0f;
  float param2 = 0.0f;
  uint8_t confirmation = 0;  // 0 on the first transmission, then 1, 2, ...
};

enum class Phase { Idle, RequestingOffboard, RequestingArm, Confirming, Offboard, Failsafe };
const char* to_string(Phase phase);

struct SupervisorEvent {
  std::string text;
  bool warning = false;
  // The attempt ended without passiflight asking for it (PX4 refused, left OFFBOARD, went
  // silent): the bridge disarms its own vehicle base so its status tells the truth.
  bool disarm_base = false;
};

class OffboardSupervisor {
 public:
  explicit OffboardSupervisor(const SupervisorConfig& config);

  void on_px4_status(const Px4Status& status, uint64_t now_ns);
  void on_ack(uint32_t command, uint8_t result, uint64_t now_ns);
  // passiflight's vehicle base accepted an ARM: go for OFFBOARD, then ARM.
  void request_arm(uint64_t now_ns);
  // passiflight DISARM (kill = false) or KILL (kill = true, PX4's forced disarm: motors stop even
  // in the air).
  void request_disarm(bool kill, uint64_t now_ns);
  // passiflight's commands went stale (the vehicle base cut the motors).
  void commands_lost(uint64_t now_ns);

  struct Actions {
    bool send_heartbeat = false;
    std::vector<Px4Command> commands;
  };
  // Call often (every bridge loop): timers, retries, phase changes.
  Actions step(uint64_t now_ns);

  bool setpoints_allowed(uint64_t now_ns) const;
  // For the vehicle base's ARM check: PX4 heard recently and its pre-flight checks pass.
  bool px4_ready(uint64_t now_ns, std::string* why) const;
  Phase phase() const;
  bool heartbeat_enabled() const;
  std::optional<Px4Status> last_status() const;
  std::vector<SupervisorEvent> take_events();

 private:
  struct Pending {
    Px4Command command;
    uint64_t sent_ns = 0;
    int attempts = 0;
  };
  void send_locked(const Px4Command& command, uint64_t now_ns, Actions* actions);
  void end_attempt_locked(const std::string& why, bool warning, bool disarm_base);
  void event_locked(const std::string& text, bool warning = false, bool disarm_base = false);
  bool px4_fresh_locked(uint64_t now_ns) const;
  bool px4_in_offboard_locked() const;
  Px4Command failsafe_command() const;

  SupervisorConfig config_;
  mutable std::mutex mutex_;
  Phase phase_ = Phase::Idle;
  bool heartbeat_on_ = true;
  bool heartbeat_started_ = false;
  uint64_t heartbeat_since_ns_ = 0;
  uint64_t last_heartbeat_ns_ = 0;
  std::optional<Px4Status> status_;
  uint64_t status_ns_ = 0;
  bool silent_reported_ = false;
  std::optional<Pending> pending_;
  std::vector<Px4Command> queued_;  // sent at the next step (requests arrive on DDS threads)
  uint64_t confirm_deadline_ns_ = 0;
  std::vector<SupervisorEvent> events_;
};

}  // namespace pf::px4

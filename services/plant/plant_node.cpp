#include "plant/plant_node.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "sim/periodic_schedule.hpp"
#include "support/clock_qos.hpp"
#include "support/lockstep_ack.hpp"
#include "support/msg_convert.hpp"
#include "support/vehicle_status_message.hpp"

namespace pf::plant {
namespace {
constexpr auto kResendPeriod = std::chrono::milliseconds(500);
constexpr const char* kLockstepArmer = "pf-plant (lockstep: armed at start)";

vehicle::Command to_command(const pf::msg::ActuatorCommand& c) {
  vehicle::Command cmd;
  cmd.state_stamp_ns = c.state_stamp_ns();
  cmd.thrust = c.thrust();
  cmd.torque_body = service::to_eigen(c.torque_body());
  cmd.controller_ready = c.inputs_fresh();
  return cmd;
}

sim::PlantConfig plant_config(const PlantConfig& c, const sim::LoopTiming& timing) {
  return {c.vehicle, c.actuator_limits, c.ground, timing.plant_substeps};
}
// Commands come once per plant step: one late is tolerated, two missing in a row are not (the
// lockstep timeouts' rule).
constexpr double kCommandLatePeriods = 2.5;

vehicle::SafetyConfig with_late_default(vehicle::SafetyConfig s, const sim::LoopTiming& timing) {
  if (s.command_late_s == 0.0) s.command_late_s = kCommandLatePeriods * timing.attitude_period_s();
  return s;
}
}  // namespace

PlantNode::PlantNode(const PlantConfig& config, const dds::CommonOptions& common,
                     const sim::LoopTiming& timing)
    : config_(config),
      common_(common),
      timing_(timing),
      fault_(service::parse_lockstep_fault(config.fault, config.clock == service::ClockMode::Lockstep,
                                           {"imu-stop"})),
      qos_(service::qos_set(config.clock)),
      vehicle_(with_late_default(config.safety, timing), plant_config(config, timing), config.initial),
      imu_model_(sim::noise_by_name(config.noise), config.seed),
      participant_(common.domain, "pf-plant", service::participant_profile(config.clock)),
      health_(participant_, common.vehicle, "pf-plant"),
      peers_(participant_, common.vehicle),
      latency_(timing.attitude_period_ns) {
  const bool lockstep = config_.clock == service::ClockMode::Lockstep;
  arm_pending_ = lockstep && config_.arm_at_start;
  truth_writer_ = participant_.make_writer<pf::msg::SimTruthPubSubType>(dds::kSimTruth, qos_);
  imu_writer_ = participant_.make_writer<pf::msg::ImuStatePubSubType>(dds::kImu, qos_);
  status_writer_ = participant_.make_writer<pf::msg::VehicleStatusPubSubType>(dds::kVehicleStatus, qos_);
  clock_writer_ = participant_.make_writer<pf::msg::LockstepClockPubSubType>(dds::kLockstepClock);
  if (lockstep)
    sensing_truth_writer_ = participant_.make_writer<pf::msg::SimTruthPubSubType>(dds::kLockstepTruth, qos_);
  auto on_command = [this, lockstep](const pf::msg::ActuatorCommand& c) {
    if (c.vehicle_id() != common_.vehicle) return;
    if (!lockstep) {
      // Realtime: straight into the vehicle's checks, on the vehicle clock of the step in flight.
      latency_.answered(c.state_stamp_ns(), static_cast<int64_t>(service::monotonic_ns()));
      vehicle_.submit(to_command(c), vehicle_now_ns_.load());
      return;
    }
    {
      std::lock_guard lock(mutex_);
      latest_command_ = to_command(c);
      if (run_.active) {
        advance_lockstep();
        return;
      }
    }
    cv_.notify_all();
  };
  command_reader_ = participant_.make_reader<pf::msg::ActuatorCommandPubSubType>(
      dds::kCommand, on_command, qos_, [this] { vehicle_.deadline_missed(vehicle_now_ns_.load()); });
  control_reader_ = participant_.make_reader<pf::msg::VehicleControlPubSubType>(
      dds::kVehicleControl, [this](const pf::msg::VehicleControl& c) { on_control(c); });
  ack_reader_ = participant_.make_reader<pf::msg::LockstepAckPubSubType>(
      dds::kLockstepAck, [this](const pf::msg::LockstepAck& a) {
        if (a.vehicle_id() != common_.vehicle) return;
        {
          std::lock_guard lock(mutex_);
          acks_.record(a.node().to_string(), service::ledger_answer(a));
          if (run_.active) {
            advance_lockstep();
            return;
          }
        }
        cv_.notify_all();
      });
  clock_msg_.vehicle_id(common.vehicle);
  service::set_sensor_counts(clock_msg_, acks_.counts(config.lockstep_sensors));
  clock_msg_.lookahead(config.lookahead);
}

void PlantNode::on_control(const pf::msg::VehicleControl& c) {
  if (c.vehicle_id() != common_.vehicle) return;
  if (c.action() > pf::msg::CONTROL_KILL) {
    spdlog::warn("ignored a vehicle control with unknown action {} from '{}'", c.action(),
                 c.sender().to_string());
    return;
  }
  const auto action = static_cast<vehicle::ControlAction>(c.action());
  const auto result = vehicle_.control(action, c.sender().to_string(), vehicle_now_ns_.load());
  if (!result.accepted)
    spdlog::warn("{} from '{}' refused: {}", vehicle::to_string(action), c.sender().to_string(),
                 result.reason);
}

void PlantNode::publish_state(uint64_t step, bool sensing) {
  // First what the step's critical path starts from: where a sensor answers, the truth it
  // measures (a mocap frames it before the controller can answer), on both topics, since a
  // mocap that frames every step reads the full one; elsewhere the IMU sample the controller
  // answers at once, and the truth for the recorder after it.
  const pf::msg::SimTruth truth = truth_message(step);
  if (sensing) {
    // Where no sensor reads the copy (a mocap framing every step reads the full topic), it is
    // not written at all. One that matched late gets it with the re-sent clock.
    sensing_truth_skipped_ = sensing_truth_writer_.matched() == 0;
    if (!sensing_truth_skipped_) sensing_truth_writer_.write(truth);
    truth_writer_.write(truth);
  }
  publish_imu(step);
  if (!sensing) truth_writer_.write(truth);
  publish_status(timing_.stamp_ns(step), false);
}

void PlantNode::publish_imu(uint64_t step) {
  const uint64_t stamp = timing_.stamp_ns(step);
  const sim::RigidBodyState& state = vehicle_.plant().state();
  imu_sent_ = false;
  if (fault_.active(stamp)) {
    if (!imu_fault_logged_)
      spdlog::warn("fault injected: IMU stream stopped at t = {:.3f} s", timing_.time_s(step));
    imu_fault_logged_ = true;
    return;
  }
  const sim::ImuMeasurement m = imu_model_.measure(state);
  pf::msg::ImuState imu;
  imu.vehicle_id(common_.vehicle);
  imu.stamp_ns(stamp);
  imu.seq(step);
  imu.orientation(service::to_array(m.orientation));
  imu.omega_body(service::to_array(m.omega_body));
  imu.accel_body(service::to_array(specific_force_body(step, state)));
  if (config_.clock != service::ClockMode::Lockstep)
    latency_.published(stamp, static_cast<int64_t>(service::monotonic_ns()));
  imu_sent_ = imu_writer_.write(imu);
  if (imu_sent_) ++imu_published_;
}

pf::msg::SimTruth PlantNode::truth_message(uint64_t step) const {
  const sim::RigidBodyState& state = vehicle_.plant().state();
  const sim::ActuatorInput& applied = vehicle_.plant().applied();
  pf::msg::SimTruth truth;
  truth.vehicle_id(common_.vehicle);
  truth.stamp_ns(timing_.stamp_ns(step));
  truth.step(step);
  truth.position(service::to_array(state.position));
  truth.velocity(service::to_array(state.velocity));
  truth.orientation(service::to_array(state.orientation));
  truth.omega_body(service::to_array(state.omega_body));
  truth.thrust(applied.thrust);
  truth.torque_body(service::to_array(applied.torque_body));
  return truth;
}

Eigen::Vector3d PlantNode::specific_force_body(uint64_t step, const sim::RigidBodyState& state) {
  // What an ideal accelerometer reads averaged over the step that just ended: the velocity change
  // minus gravity. Unlike thrust / m it sees the ground: +g at rest, a spike at touchdown.
  const Eigen::Vector3d gravity_up(0.0, 0.0, config_.vehicle.gravity);
  Eigen::Vector3d world = gravity_up;
  if (previous_velocity_ && step > 0)
    world += (state.velocity - *previous_velocity_) / timing_.attitude_period_s();
  else if (!vehicle_.plant().on_ground())
    world = state.orientation * sim::specific_force_body(vehicle_.plant().applied(), config_.vehicle);
  previous_velocity_ = state.velocity;
  return state.orientation.conjugate() * world;
}

void PlantNode::publish_status(uint64_t now_ns, bool force) {
  // Read every step: into a buffer kept across steps, so the reason's copy allocates nothing.
  vehicle_.fill_status(status_buffer_, now_ns);
  const vehicle::VehicleStatus& s = status_buffer_;
  const uint64_t period_ns = static_cast<uint64_t>(config_.status_period_s * 1e9);
  const bool due = force || s.version != last_status_version_ || now_ns >= last_status_ns_ + period_ns;
  if (!due) return;
  last_status_version_ = s.version;
  last_status_ns_ = now_ns;
  const pf::msg::VehicleStatus m = service::to_status_message(s, common_.vehicle, now_ns);
  if (status_writer_.write(m)) ++statuses_published_;
  if (s.arming != last_arming_) {
    last_arming_ = s.arming;
    health_.set(s.arming == vehicle::Arming::Armed ? pf::msg::HEALTH_READY : pf::msg::HEALTH_DEGRADED,
                std::string("vehicle ") + vehicle::to_string(s.arming) + ": " + s.reason);
  }
}

void PlantNode::publish_clock(uint64_t step, uint8_t phase, const std::vector<std::string>& asked) {
  clock_msg_.asked().clear();
  for (const auto& sensor : asked) clock_msg_.asked().emplace_back(sensor);
  clock_msg_.step(step);
  clock_msg_.stamp_ns(timing_.stamp_ns(step));
  clock_msg_.phase(phase);
  clock_msg_.imu_count(imu_published_);
  clock_msg_.command_count(commands_for_steps_);
  clock_msg_.status_count(statuses_published_);
  service::set_sensor_counts(clock_msg_, acks_.counts(config_.lockstep_sensors));
  clock_writer_.write(clock_msg_);
}

bool PlantNode::wait_answered(uint64_t step, const std::function<bool()>& answered,
                              const std::function<std::string()>& who, bool resend_clock) {
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.step_timeout_s);
  std::unique_lock lock(mutex_);
  while (!answered()) {
    if (dds::StopSignal::requested()) return false;
    if (std::chrono::steady_clock::now() > give_up) {
      throw std::runtime_error("lockstep: no answer from " + who() + " for step " + std::to_string(step) +
                               " within " + std::to_string(config_.step_timeout_s) + " s");
    }
    if (!cv_.wait_for(lock, kResendPeriod, answered) && resend_clock) {
      lock.unlock();
      clock_writer_.write(clock_msg_);  // same sample again: peers answer duplicates idempotently
      lock.lock();
    }
  }
  return true;
}

std::vector<std::string> PlantNode::sensors_to_ask(uint64_t stamp_ns) const {
  if (!config_.lookahead) return config_.lockstep_sensors;
  return acks_.to_ask(config_.lockstep_sensors, stamp_ns);
}

bool PlantNode::wait_for_acks(uint64_t step, const std::vector<std::string>& nodes, bool resend_clock) {
  auto silent = [&] { return acks_.silent(nodes, step); };
  return wait_answered(
      step, [&] { return silent().empty(); }, silent, resend_clock);
}

void PlantNode::step_vehicle(uint64_t k) {
  const uint64_t now = timing_.stamp_ns(k);
  vehicle_.tick(now);
  const sim::StepReport report = vehicle_.step(timing_.attitude_period_s());
  if (vehicle_.plant().diverged()) {
    throw std::runtime_error(
        "the simulated vehicle diverged at t = " + std::to_string(timing_.time_s(k + 1)) +
        " s: " + vehicle_.plant().divergence_reason());
  }
  if (report.touched_down) {
    spdlog::info("touchdown at t = {:.3f} s, {:.3f} m/s", timing_.time_s(k + 1), report.touchdown_speed_mps);
  }
  if (report.lifted_off) spdlog::info("lift-off at t = {:.3f} s", timing_.time_s(k + 1));
}

int PlantNode::run() {
  health_.set(pf::msg::HEALTH_READY,
              std::string("clock ") + service::to_string(config_.clock) + "; vehicle disarmed");
  return config_.clock == service::ClockMode::Lockstep ? run_lockstep() : run_realtime();
}

bool PlantNode::wait_for_peers(const std::vector<std::string>& nodes, const char* mode) {
  spdlog::info("{}: waiting for {} peer(s) to be ready", mode, nodes.size());
  std::vector<std::string> missing;
  if (!peers_.wait_ready(
          nodes, std::chrono::milliseconds(static_cast<int64_t>(config_.start_timeout_s * 1000)), &missing)) {
    if (dds::StopSignal::requested()) return false;
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw std::runtime_error(
        fmt::format("{}: peers not ready after {:g} s: {}", mode, config_.start_timeout_s, list));
  }
  return true;
}

int PlantNode::run_lockstep() {
  if (!wait_for_peers(config_.wait_for, "lockstep")) return 0;
  const uint64_t steps = timing_.steps_for(config_.duration_s);
  spdlog::info("lockstep: {} steps of {} ns ({} s simulated)", steps, timing_.attitude_period_ns,
               config_.duration_s);
  const auto wall_start = std::chrono::steady_clock::now();
  {
    std::unique_lock lock(mutex_);
    run_ = LockstepRun{};
    run_.active = true;
    run_.steps = steps;
    run_.window = config_.end_ack_from.empty() ? 0 : config_.recorder_window_steps;
    run_.progress_at = std::chrono::steady_clock::now();
    advance_lockstep();
    const auto timeout = std::chrono::duration<double>(config_.step_timeout_s);
    while (run_.active) {
      if (dds::StopSignal::requested()) {
        run_.active = false;
        return 0;
      }
      cv_.wait_for(lock, kResendPeriod, [&] { return !run_.active; });
      if (!run_.active) break;
      const auto quiet = std::chrono::steady_clock::now() - run_.progress_at;
      if (quiet > timeout) {
        run_.active = false;
        throw std::runtime_error("lockstep: no answer from " + lockstep_waits_for() + " within " +
                                 std::to_string(config_.step_timeout_s) + " s");
      }
      // Same sample again: a peer that matched late or lost it answers, duplicates are answered
      // idempotently. Not while the recorder window holds a step back: nobody lost a clock then,
      // and a re-sent CONTROL phase would make the controller publish its last command twice.
      if (quiet >= kResendPeriod && run_.in_flight) {
        if (run_.sensing && sensing_truth_skipped_ && sensing_truth_writer_.matched() > 0) {
          sensing_truth_writer_.write(truth_message(run_.step));  // the step's state: not flown yet
          sensing_truth_skipped_ = false;
        }
        if (run_.clock_sent) clock_writer_.write(clock_msg_);
      }
    }
    if (run_.error) std::rethrow_exception(run_.error);
    vehicle_now_ns_.store(timing_.stamp_ns(steps));
    publish_state(steps);
    publish_clock(steps, pf::msg::PHASE_END);
  }
  if (!config_.end_ack_from.empty() && !wait_for_acks(steps, config_.end_ack_from)) return 0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const auto& plant = vehicle_.plant();
  auto mean_us = [](std::chrono::nanoseconds total, uint64_t count) {
    return count > 0 ? std::chrono::duration<double, std::micro>(total).count() / static_cast<double>(count)
                     : 0.0;
  };
  spdlog::info(
      "lockstep run finished: {} steps, {:.3f} s wall ({:.1f}x real time), {:.1f} us per step, {} sensing "
      "rounds ({} of them asked for by a clock, the others volunteered); a step with a sensing round took "
      "{:.1f} us, one without {:.1f} us (from state out to the step's last answer); {} touchdown(s), "
      "hardest {:.3f} m/s",
      steps, wall, config_.duration_s / wall, steps > 0 ? wall * 1e6 / static_cast<double>(steps) : 0.0,
      run_.sensing_steps, sense_rounds_, mean_us(run_.sensing_wall, run_.sensing_steps),
      mean_us(run_.control_wall, steps - run_.sensing_steps), plant.touchdowns(),
      plant.max_touchdown_speed_mps());
  health_.set(pf::msg::HEALTH_STOPPING, "run finished");
  return 0;
}

void PlantNode::report_latency() const {
  const sim::CommandLatency::Summary s = latency_.summary();
  spdlog::info(
      "commands: {} periods answered, IMU published -> command received p50 {:.1f} us, p99 {:.1f} us, p99.9 "
      "{:.1f} us, max {:.1f} us; {} missed periods (longest streak {})",
      s.answered, s.p50_us, s.p99_us, s.p999_us, s.max_us, s.missed, s.longest_missed_streak);
  const char* run_dir = std::getenv("PF_RUN_DIR");
  if (run_dir == nullptr) return;
  const std::string path = std::string(run_dir) + "/latency-pf-plant.json";
  const nlohmann::json report = {{"node", "pf-plant"},
                                 {"period_ns", timing_.attitude_period_ns},
                                 {"answered", s.answered},
                                 {"missed", s.missed},
                                 {"longest_missed_streak", s.longest_missed_streak},
                                 {"p50_us", s.p50_us},
                                 {"p99_us", s.p99_us},
                                 {"p999_us", s.p999_us},
                                 {"max_us", s.max_us}};
  std::ofstream out(path);
  out << report.dump() << "\n";
  if (!out) spdlog::warn("cannot write {}", path);
}

void PlantNode::advance_lockstep() {
  if (!run_.active) return;
  try {
    for (;;) {
      if (!run_.in_flight) {
        if (run_.step == run_.steps) {
          run_.active = false;  // every step flown: the main thread sends the END
          cv_.notify_all();
          return;
        }
        if (!start_step()) return;
      }
      if (!step_answered()) return;
      finish_step();
    }
  } catch (...) {
    run_.error = std::current_exception();
    run_.active = false;
    cv_.notify_all();
  }
}

bool PlantNode::start_step() {
  const uint64_t k = run_.step;
  // Checked as often as the recorder acks its progress, so the window holds at worst that many
  // steps more than configured, far inside the histories.
  if (run_.window > 0 && k > run_.window && k % pf::msg::RECORDER_PROGRESS_EVERY == 0 &&
      !acks_.silent(config_.end_ack_from, k - run_.window).empty()) {
    return false;
  }
  const uint64_t stamp = timing_.stamp_ns(k);
  vehicle_now_ns_.store(stamp);
  // At a sensing step the controller, which reads the sensors' acks too, answers as soon as it
  // holds what they count: sensing and control overlap. At a step no sensor can publish at, the
  // controller's own copy of the lookahead tells it the same, and it answers the IMU sample.
  acks_.enter_step(k, stamp);
  run_.asked = sensors_to_ask(stamp);
  // A promised frame needs no ack, but its truth must reach a mocap that reads only these steps.
  run_.sensing = !run_.asked.empty() || volunteer_awaited() ||
                 (config_.lookahead && acks_.any_promised_frame(config_.lockstep_sensors));
  const auto started = std::chrono::steady_clock::now();
  publish_state(k, run_.sensing);
  run_.clock_sent = true;
  if (!run_.asked.empty()) {
    ++sense_rounds_;
    publish_clock(k, pf::msg::PHASE_SENSE, run_.asked);
  } else if (!config_.lookahead || !imu_sent_) {
    publish_clock(k, pf::msg::PHASE_CONTROL);
  } else if (k % pf::msg::RECORDER_PROGRESS_EVERY == 0) {
    publish_clock(k, pf::msg::PHASE_PROGRESS);
  } else {
    run_.clock_sent = false;
  }
  run_.in_flight = true;
  run_.progress_at = std::chrono::steady_clock::now();
  run_.started_at = started;
  return true;
}

bool PlantNode::command_answers_step() const {
  return latest_command_ && latest_command_->state_stamp_ns == timing_.stamp_ns(run_.step);
}

bool PlantNode::step_answered() const {
  const uint64_t k = run_.step;
  if (!run_.asked.empty() && !acks_.silent(run_.asked, k).empty()) return false;
  // A volunteer's ack keeps this copy of its lookahead and count current for the next clocks;
  // the controller waited for it before commanding, so it rarely keeps the step waiting.
  if (volunteer_awaited()) return false;
  return command_answers_step() || acks_.answered(service::kControllerPeer, k);
}

bool PlantNode::volunteer_awaited() const {
  return config_.lookahead &&
         acks_.any_volunteer_awaited(config_.lockstep_sensors, run_.step, timing_.stamp_ns(run_.step));
}

std::string PlantNode::awaited_volunteers() const {
  if (!config_.lookahead) return {};
  return acks_.awaited_volunteers(config_.lockstep_sensors, run_.step, timing_.stamp_ns(run_.step));
}

void PlantNode::finish_step() {
  const uint64_t k = run_.step;
  const uint64_t stamp = timing_.stamp_ns(k);
  if (command_answers_step()) {
    ++commands_for_steps_;
    const vehicle::Command command = *latest_command_;
    // The first command the controller sends ready arms the vehicle and is applied at once.
    if (vehicle_.submit(command, stamp) == vehicle::Verdict::NotArmed && arm_pending_ &&
        vehicle_.control(vehicle::ControlAction::Arm, kLockstepArmer, stamp).accepted) {
      arm_pending_ = false;
      vehicle_.submit(command, stamp);
    }
  }
  step_vehicle(k);
  const uint64_t second = timing_.stamp_ns(k + 1) / 5'000'000'000ull;
  if (second != run_.last_report) {
    run_.last_report = second;
    spdlog::info("t = {:.0f} s simulated", timing_.time_s(k + 1));
  }
  run_.in_flight = false;
  ++run_.step;
  run_.progress_at = std::chrono::steady_clock::now();
  if (run_.sensing) {
    run_.sensing_wall += run_.progress_at - run_.started_at;
    ++run_.sensing_steps;
  } else {
    run_.control_wall += run_.progress_at - run_.started_at;
  }
}

std::string PlantNode::lockstep_waits_for() const {
  const uint64_t k = run_.step;
  if (!run_.in_flight)
    return acks_.silent(config_.end_ack_from, k - run_.window) + " for step " +
           std::to_string(k - run_.window);
  std::string who = run_.asked.empty() ? std::string() : acks_.silent(run_.asked, k);
  const std::string volunteers = awaited_volunteers();
  if (!volunteers.empty()) who += (who.empty() ? "" : ", ") + volunteers;
  if (!step_answered() && who.empty()) {
    who = "the controller";
    // It answers once it holds the promised sample: the sensor that promised may be the one gone.
    const std::string promised = config_.lookahead ? acks_.promised_frame_of(config_.lockstep_sensors) : "";
    if (!promised.empty()) who += " (which waits for the sample " + promised + " promised for this step)";
  }
  return who + " for step " + std::to_string(k);
}

int PlantNode::run_realtime() {
  if (!config_.realtime_wait_for.empty() && !wait_for_peers(config_.realtime_wait_for, "realtime")) return 0;
  const uint64_t steps = config_.duration_s > 0.0 ? timing_.steps_for(config_.duration_s) : UINT64_MAX;
  sim::PeriodicSchedule schedule(std::chrono::nanoseconds(timing_.attitude_period_ns),
                                 std::chrono::steady_clock::now());
  spdlog::info("realtime: stepping at {} Hz; the vehicle rests on the ground until it is armed and commanded",
               1e9 / timing_.attitude_period_ns);
  for (uint64_t k = 0; k < steps && !dds::StopSignal::requested(); ++k) {
    vehicle_now_ns_.store(timing_.stamp_ns(k));
    publish_state(k);
    step_vehicle(k);
    // What this step's staleness check found (commands late, a cut) goes out now, not a step later.
    publish_status(timing_.stamp_ns(k), false);
    if (const auto late = schedule.advance(std::chrono::steady_clock::now());
        late && schedule.overruns() % 100 == 1) {
      spdlog::warn("realtime: step {} late by {} us (overrun #{})", k,
                   std::chrono::duration_cast<std::chrono::microseconds>(*late).count(), schedule.overruns());
    }
    if (dds::StopSignal::wait_for(schedule.due() - std::chrono::steady_clock::now())) break;
  }
  const auto& plant = vehicle_.plant();
  spdlog::info("realtime run finished: {} touchdown(s), hardest {:.3f} m/s", plant.touchdowns(),
               plant.max_touchdown_speed_mps());
  report_latency();
  health_.set(pf::msg::HEALTH_STOPPING, "run finished");
  return 0;
}

}  // namespace pf::plant

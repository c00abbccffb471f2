#include "plant/plant_node.hpp"

#include <spdlog/spdlog.h>

#include <thread>

#include "support/msg_convert.hpp"

namespace pf::plant {
namespace {
constexpr auto kResendPeriod = std::chrono::milliseconds(500);
}

PlantNode::PlantNode(const PlantConfig& config, const dds::CommonOptions& common, const sim::LoopTiming& timing)
    : config_(config),
      common_(common),
      timing_(timing),
      participant_(common.domain, "pf-plant"),
      health_(participant_, common.vehicle, "pf-plant"),
      peers_(participant_, common.vehicle),
      state_(config.initial),
      imu_model_(sim::noise_by_name(config.noise), config.seed) {
  truth_writer_ = participant_.make_writer<pf::msg::SimTruthPubSubType>(dds::kSimTruth);
  imu_writer_ = participant_.make_writer<pf::msg::ImuStatePubSubType>(dds::kImu);
  clock_writer_ = participant_.make_writer<pf::msg::LockstepClockPubSubType>(dds::kLockstepClock);
  command_reader_ = participant_.make_reader<pf::msg::ActuatorCommandPubSubType>(
      dds::kCommand, [this](const pf::msg::ActuatorCommand& c) {
        if (c.vehicle_id() != common_.vehicle) return;
        Command cmd;
        cmd.state_stamp_ns = c.state_stamp_ns();
        cmd.received_mono_ns = service::monotonic_ns();
        cmd.input.thrust = c.thrust();
        cmd.input.torque_body = service::to_eigen(c.torque_body());
        if (!std::isfinite(cmd.input.thrust) || !cmd.input.torque_body.allFinite()) {
          spdlog::warn("dropped a non-finite command (state stamp {} ns)", c.state_stamp_ns());
          return;
        }
        {
          std::lock_guard lock(mutex_);
          latest_command_ = cmd;
          ++commands_received_;
        }
        cv_.notify_all();
      });
  ack_reader_ = participant_.make_reader<pf::msg::LockstepAckPubSubType>(dds::kLockstepAck, [this](const pf::msg::LockstepAck& a) {
    if (a.vehicle_id() != common_.vehicle) return;
    {
      std::lock_guard lock(mutex_);
      auto& slot = acks_[a.node().to_string()];
      if (a.step() >= slot.first) slot = {a.step(), a.published_count()};
    }
    cv_.notify_all();
  });
  clock_msg_.vehicle_id(common.vehicle);
}

void PlantNode::publish_state(uint64_t step, const sim::ActuatorInput& applied) {
  const uint64_t stamp = timing_.stamp_ns(step);
  pf::msg::SimTruth truth;
  truth.vehicle_id(common_.vehicle);
  truth.stamp_ns(stamp);
  truth.step(step);
  truth.position(service::to_array(state_.position));
  truth.velocity(service::to_array(state_.velocity));
  truth.orientation(service::to_array(state_.orientation));
  truth.omega_body(service::to_array(state_.omega_body));
  truth.thrust(applied.thrust);
  truth.torque_body(service::to_array(applied.torque_body));
  truth_writer_.write(truth);

  const sim::ImuMeasurement m = imu_model_.measure(state_);
  pf::msg::ImuState imu;
  imu.vehicle_id(common_.vehicle);
  imu.stamp_ns(stamp);
  imu.seq(step);
  imu.orientation(service::to_array(m.orientation));
  imu.omega_body(service::to_array(m.omega_body));
  imu.accel_body(service::to_array(sim::specific_force_body(applied, config_.vehicle)));
  imu_writer_.write(imu);
}

void PlantNode::publish_clock(uint64_t step, uint8_t phase) {
  clock_msg_.step(step);
  clock_msg_.stamp_ns(timing_.stamp_ns(step));
  clock_msg_.phase(phase);
  {
    std::lock_guard lock(mutex_);
    clock_msg_.mocap_count(acks_.count(service::kMocapPeer) ? acks_[service::kMocapPeer].second : 0);
    clock_msg_.setpoint_count(acks_.count(service::kSetpointPeer) ? acks_[service::kSetpointPeer].second : 0);
  }
  clock_writer_.write(clock_msg_);
}

bool PlantNode::wait_answered(const std::function<bool()>& answered, const std::function<std::string()>& who,
                              bool resend_clock) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(config_.step_timeout_s);
  std::unique_lock lock(mutex_);
  while (!answered()) {
    if (dds::StopSignal::requested()) return false;
    if (std::chrono::steady_clock::now() > give_up) {
      throw std::runtime_error("lockstep: no answer from " + who() + " for step " + std::to_string(clock_msg_.step()) +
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

bool PlantNode::wait_for_acks(uint64_t step, const std::vector<std::string>& nodes, bool resend_clock) {
  auto silent = [&] {
    std::string list;
    for (const auto& n : nodes) {
      auto it = acks_.find(n);
      if (it == acks_.end() || it->second.first < step) list += (list.empty() ? "" : ", ") + n;
    }
    return list;
  };
  return wait_answered([&] { return silent().empty(); }, silent, resend_clock);
}

std::optional<sim::ActuatorInput> PlantNode::wait_for_command(uint64_t step) {
  const uint64_t stamp = timing_.stamp_ns(step);
  auto answered = [&] { return latest_command_ && latest_command_->state_stamp_ns == stamp; };
  if (!wait_answered(answered, [] { return std::string("the controller"); })) return std::nullopt;
  std::lock_guard lock(mutex_);
  return latest_command_->input;
}

int PlantNode::run() {
  health_.set(pf::msg::HEALTH_READY, std::string("clock ") + service::to_string(config_.clock));
  return config_.clock == service::ClockMode::Lockstep ? run_lockstep() : run_realtime();
}

int PlantNode::run_lockstep() {
  std::vector<std::string> missing;
  spdlog::info("lockstep: waiting for {} peer(s) to be ready", config_.wait_for.size());
  if (!peers_.wait_ready(config_.wait_for, std::chrono::milliseconds(static_cast<int64_t>(config_.start_timeout_s * 1000)), &missing)) {
    if (dds::StopSignal::requested()) return 0;
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw std::runtime_error("lockstep: peers not ready after " + std::to_string(config_.start_timeout_s) + " s: " + list);
  }
  const uint64_t steps = timing_.steps_for(config_.duration_s);
  spdlog::info("lockstep: {} steps of {} ns ({} s simulated)", steps, timing_.attitude_period_ns, config_.duration_s);
  const auto wall_start = std::chrono::steady_clock::now();
  sim::ActuatorInput applied;
  const double dt = timing_.plant_dt_s();
  uint64_t last_report = 0;
  const uint64_t window = config_.end_ack_from.empty() ? 0 : config_.recorder_window_steps;
  for (uint64_t k = 0; k < steps; ++k) {
    // Checked as often as the recorder acks its progress, so the window holds at worst that
    // many steps more than configured, far inside the histories. No clock re-send while waiting
    // here: nobody lost a clock, and a re-sent CONTROL phase would make the controller publish
    // its last command twice.
    if (window > 0 && k > window && k % pf::msg::RECORDER_PROGRESS_EVERY == 0 &&
        !wait_for_acks(k - window, config_.end_ack_from, false)) {
      return 0;
    }
    publish_state(k, applied);
    publish_clock(k, pf::msg::PHASE_SENSE);
    if (!wait_for_acks(k, config_.lockstep_sensors)) return 0;
    publish_clock(k, pf::msg::PHASE_CONTROL);
    const auto command = wait_for_command(k);
    if (!command) return 0;
    applied = sim::saturate(*command, config_.actuator_limits);
    for (uint32_t s = 0; s < timing_.plant_substeps; ++s) state_ = sim::rk4_step(state_, applied, config_.vehicle, dt);
    if (const std::string why = sim::divergence_reason(state_); !why.empty()) {
      throw std::runtime_error("the simulated vehicle diverged at t = " + std::to_string(timing_.time_s(k + 1)) + " s: " + why);
    }
    const uint64_t second = timing_.stamp_ns(k + 1) / 5'000'000'000ull;
    if (second != last_report) {
      last_report = second;
      spdlog::info("t = {:.0f} s simulated", timing_.time_s(k + 1));
    }
  }
  publish_state(steps, applied);
  publish_clock(steps, pf::msg::PHASE_END);
  if (!config_.end_ack_from.empty() && !wait_for_acks(steps, config_.end_ack_from)) return 0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  spdlog::info("lockstep run finished: {} steps, {:.3f} s wall ({:.1f}x real time)", steps, wall, config_.duration_s / wall);
  health_.set(pf::msg::HEALTH_STOPPING, "run finished");
  return 0;
}

int PlantNode::run_realtime() {
  const uint64_t steps = config_.duration_s > 0.0 ? timing_.steps_for(config_.duration_s) : UINT64_MAX;
  const auto period = std::chrono::nanoseconds(timing_.attitude_period_ns);
  const double dt = timing_.plant_dt_s();
  const uint64_t command_timeout_ns = static_cast<uint64_t>(config_.command_timeout_s * 1e9);
  auto next = std::chrono::steady_clock::now();
  sim::ActuatorInput applied;
  bool flying = false, stale_warned = false;
  uint64_t overruns = 0;
  spdlog::info("realtime: stepping at {} Hz; the vehicle rests until the first command", 1e9 / timing_.attitude_period_ns);
  for (uint64_t k = 0; k < steps && !dds::StopSignal::requested(); ++k) {
    publish_state(k, applied);
    std::optional<Command> command;
    {
      std::lock_guard lock(mutex_);
      command = latest_command_;
    }
    if (command) {
      flying = true;
      const bool stale = service::monotonic_ns() - command->received_mono_ns > command_timeout_ns;
      if (stale && !stale_warned) spdlog::warn("commands stale for more than {} s: thrust cut", config_.command_timeout_s);
      stale_warned = stale;
      applied = stale ? sim::ActuatorInput{} : sim::saturate(command->input, config_.actuator_limits);
    }
    if (flying) {
      for (uint32_t s = 0; s < timing_.plant_substeps; ++s) state_ = sim::rk4_step(state_, applied, config_.vehicle, dt);
      if (const std::string why = sim::divergence_reason(state_); !why.empty()) {
        throw std::runtime_error("the simulated vehicle diverged at t = " + std::to_string(timing_.time_s(k + 1)) + " s: " + why);
      }
    }
    next += period;
    const auto now = std::chrono::steady_clock::now();
    if (now > next + 10 * period) {
      if (overruns++ % 100 == 0) spdlog::warn("realtime: step {} late by {} us (overrun #{})", k, std::chrono::duration_cast<std::chrono::microseconds>(now - next).count(), overruns);
      next = now;  // never try to catch up in a burst
    }
    if (dds::StopSignal::wait_for(next - std::chrono::steady_clock::now())) break;
  }
  health_.set(pf::msg::HEALTH_STOPPING, "run finished");
  return 0;
}

}  // namespace pf::plant

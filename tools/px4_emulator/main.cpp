// pf-px4-emulator: a PX4 flight controller as pf-px4-bridge sees it through the Micro XRCE-DDS
// Agent (px4_msgs names, types, QoS and XCDR1 layouts of release 1.14 or 1.15), flying the
// simulated quadrotor. Written from PX4's documented behaviour, independently of the bridge.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "dds/app.hpp"
#include "px4_emulator/emulator_config.hpp"
#include "px4_emulator/report.hpp"

namespace {

using namespace pf::px4emu;
using pf::dds::OpaqueSample;

constexpr const char* kProcess = "pf-px4-emulator";
constexpr const char* kOutProfile = "px4-fmu:out";
constexpr const char* kInProfile = "px4-fmu:in";
// Readers take bodies well beyond every layout, so a sample of another layout reaches the size
// check and is counted instead of being dropped by Fast DDS for not fitting the history.
constexpr std::uint32_t kMaxInBody = 512;
constexpr std::uint64_t kMismatchWarnPeriodUs = 5'000'000;

std::uint64_t realtime_us() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000ull + static_cast<std::uint64_t>(ts.tv_nsec) / 1000;
}

std::array<float, 3> f3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
std::array<float, 4> f4(const Eigen::Quaterniond& q) {
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
          static_cast<float>(q.z())};
}

class Emulator {
 public:
  Emulator(const EmulatorConfig& config, const pf::dds::CommonOptions& common, std::string report_path)
      : config_(config),
        common_(common),
        report_path_(std::move(report_path)),
        commander_(config.commander),
        sim_(config.sim),
        participant_(common.domain, kProcess, pf::dds::participant_profile_for(pf::dds::QosSet::Realtime)) {
    const Release r = config_.release;
    status_ = out_writer("vehicle_status", "VehicleStatus", body_size<VehicleStatus>(r));
    odometry_ = out_writer("vehicle_odometry", "VehicleOdometry", body_size<VehicleOdometry>(r));
    attitude_ = out_writer("vehicle_attitude", "VehicleAttitude", body_size<VehicleAttitude>(r));
    ack_ = out_writer("vehicle_command_ack", "VehicleCommandAck", body_size<VehicleCommandAck>(r));
    truth_ =
        participant_.make_writer<pf::msg::SimTruthPubSubType>(pf::dds::kSimTruth, pf::dds::QosSet::Realtime);

    in_reader<OffboardControlMode>("offboard_control_mode", "OffboardControlMode",
                                   [this](const OffboardControlMode& m, std::uint64_t now) {
                                     commander_.on_offboard_control_mode(m, now);
                                   });
    in_reader<BodySetpoint>("vehicle_thrust_setpoint", "VehicleThrustSetpoint",
                            [this](const BodySetpoint& m, std::uint64_t now) {
                              commander_.on_thrust_setpoint(to_vec(m.xyz), now);
                            });
    in_reader<BodySetpoint>("vehicle_torque_setpoint", "VehicleTorqueSetpoint",
                            [this](const BodySetpoint& m, std::uint64_t now) {
                              commander_.on_torque_setpoint(to_vec(m.xyz), now);
                            });
    in_reader<VehicleCommand>("vehicle_command", "VehicleCommand",
                              [this](const VehicleCommand& m, std::uint64_t now) {
                                if (auto ack = commander_.on_command(m, now)) pending_acks_.push_back(*ack);
                              });
    in_reader<VehicleOdometry>(
        "vehicle_visual_odometry", "VehicleOdometry",
        [this](const VehicleOdometry& m, std::uint64_t now) { on_visual_odometry(m, now); });
  }

  int run() {
    const double dt = 1.0 / config_.rate_hz;
    const auto every = [&](double hz) {
      return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(config_.rate_hz / hz)));
    };
    const std::uint64_t odometry_every =
        every(config_.odometry_rate_hz > 0 ? config_.odometry_rate_hz : config_.rate_hz);
    const std::uint64_t attitude_every = every(config_.attitude_rate_hz);
    const auto status_period_us = static_cast<std::uint64_t>(1e6 / config_.status_rate_hz);
    const auto report_period_us = static_cast<std::uint64_t>(config_.report_period_s * 1e6);
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(dt * 1e9)));
    const std::uint64_t steps =
        config_.duration_s > 0
            ? static_cast<std::uint64_t>(std::llround(config_.duration_s * config_.rate_hz))
            : UINT64_MAX;
    start_us_ = realtime_us();
    spdlog::info(
        "PX4 {} emulator: system id {}, topics rt/{}fmu/..., physics {} Hz, odometry every {} step(s), "
        "COM_OF_LOSS_T {} s, failsafe {}; idle {} and disarmed on the ground",
        to_string(config_.release), config_.commander.system_id, config_.ns.empty() ? "" : config_.ns + "/",
        config_.rate_hz, odometry_every, config_.commander.com_of_loss_t_s,
        to_string(config_.commander.failsafe_action), nav_state_name(commander_.nav_state()));
    publish_status(start_us_);
    write_report(start_us_);

    // Stamps lie on a grid of whole steps anchored at a 10 ms boundary of CLOCK_REALTIME, so they
    // are real time (as PX4's, after its time sync with the Agent) and yet land exactly on the
    // frame times of the simulated mocap, which samples the truth at multiples of its period.
    const auto dt_ns = static_cast<std::uint64_t>(period.count());
    const std::uint64_t anchor_ns = (start_us_ * 1000 / 10'000'000 + 1) * 10'000'000;
    auto next = std::chrono::steady_clock::now() +
                std::chrono::nanoseconds(static_cast<std::int64_t>(anchor_ns - start_us_ * 1000));
    std::uint64_t last_status_us = start_us_, last_report_us = start_us_, overruns = 0;
    for (std::uint64_t k = 0; k < steps; ++k) {
      if (pf::dds::StopSignal::wait_for(next - std::chrono::steady_clock::now())) break;
      const auto wall = std::chrono::steady_clock::now();
      if (wall > next + 10 * period) {
        // Late: the missed grid points are integrated but not published, so the stamps never fall
        // behind real time and nothing goes out in a burst.
        const auto missed = static_cast<std::uint64_t>((wall - next) / period);
        if (overruns++ % 100 == 0)
          spdlog::warn("step {} late by {} us (overrun #{}): {} step(s) integrated unpublished", k,
                       std::chrono::duration_cast<std::chrono::microseconds>(wall - next).count(), overruns,
                       missed);
        for (std::uint64_t i = 0; i < missed && k + 1 < steps; ++i, ++k) {
          std::lock_guard lock(mutex_);
          sim_.step(commander_, (anchor_ns + k * dt_ns) / 1000, dt);
        }
        next += missed * period;
      }
      next += period;
      const std::uint64_t now = (anchor_ns + k * dt_ns) / 1000;
      StepOutcome outcome;
      NedState s;
      bool status_changed = false;
      {
        std::lock_guard lock(mutex_);
        outcome = sim_.step(commander_, now, dt);
        s = sim_.state();
        status_changed = commander_.version() != published_version_;
        if (outcome.allocation.saturated) ++saturated_steps_;
        if (sim_.plant().diverged())
          throw std::runtime_error("the simulated vehicle diverged: " + sim_.plant().divergence_reason());
      }
      if (outcome.report.touched_down)
        spdlog::info("touchdown at {:.3f} m/s", outcome.report.touchdown_speed_mps);
      if (outcome.report.lifted_off) spdlog::info("lift-off");
      publish_truth(k, now);
      if (k % odometry_every == 0) publish_odometry(s, now);
      if (k % attitude_every == 0) publish_attitude(s, now);
      if (status_changed || now >= last_status_us + status_period_us) {
        publish_status(now);
        last_status_us = now;
      }
      if (!report_path_.empty() && now >= last_report_us + report_period_us) {
        write_report(now);
        last_report_us = now;
      }
    }
    const std::uint64_t end = realtime_us();
    write_report(end);
    spdlog::info("stopped: {} touchdown(s), nav_state {}, {}", sim_.plant().touchdowns(),
                 nav_state_name(commander_.nav_state()), commander_.armed() ? "armed" : "disarmed");
    participant_.close();
    return 0;
  }

 private:
  static Eigen::Vector3d to_vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

  pf::dds::Writer<OpaqueSample> out_writer(const std::string& name, const std::string& type,
                                           std::size_t body) {
    return participant_.make_opaque_writer(topic_name(config_.ns, "out", name), type_name(type),
                                           static_cast<std::uint32_t>(body), kOutProfile);
  }

  template <class Msg>
  void in_reader(const std::string& name, const std::string& type,
                 std::function<void(const Msg&, std::uint64_t)> handle) {
    const std::string topic = topic_name(config_.ns, "in", name);
    const std::size_t expected = body_size<Msg>(config_.release);
    {
      std::lock_guard lock(mutex_);
      inputs_[topic].expected_body = expected;
    }
    readers_.push_back(participant_.make_opaque_reader(
        topic, type_name(type), kMaxInBody, kInProfile,
        [this, topic, expected, handle = std::move(handle)](const OpaqueSample& sample) {
          const std::uint64_t now = realtime_us();
          std::span<const std::uint8_t> body;
          const SampleCheck check = check_sample(sample.bytes, expected, &body);
          std::vector<VehicleCommandAck> acks;
          {
            std::lock_guard lock(mutex_);
            InputStats& in = inputs_[topic];
            ++in.received;
            if (check != SampleCheck::Ok) {
              count_mismatch(topic, in, check, sample.bytes.size(), now);
              return;
            }
            Msg m;
            decode(body, config_.release, m);
            handle(m, now);
            acks.swap(pending_acks_);
            // Published at once on every change, not only at the next status period.
            if (commander_.version() != published_version_) publish_status_locked(now);
          }
          for (auto& ack : acks) {
            if (ack_.write(OpaqueSample{to_sample(encode(ack, config_.release))}))
              ++published_["vehicle_command_ack"];
          }
        }));
  }

  void count_mismatch(const std::string& topic, InputStats& in, SampleCheck check, std::size_t sample_size,
                      std::uint64_t now) {
    ++in.layout_mismatches;
    in.last_mismatch_body = sample_size >= 4 ? sample_size - 4 : 0;
    in.last_mismatch = check == SampleCheck::SizeMismatch       ? "size"
                       : check == SampleCheck::BadEncapsulation ? "encapsulation"
                                                                : "too short";
    if (in.last_warn_us == 0 || now >= in.last_warn_us + kMismatchWarnPeriodUs) {
      spdlog::warn(
          "{}: sample not in the {} layout ({}): body of {} bytes, expected {} (up to {} with padding); "
          "{} such sample(s) so far, not decoded",
          topic, to_string(config_.release), in.last_mismatch, in.last_mismatch_body, in.expected_body,
          (in.expected_body + 3) / 4 * 4, in.layout_mismatches);
      in.last_warn_us = now;
    }
  }

  void on_visual_odometry(const VehicleOdometry& m, std::uint64_t now) {
    ++vio_.received;
    vio_.rate.add(now);
    vio_.last_receive_us = now;
    vio_.last_sample_offset_us =
        static_cast<std::int64_t>(m.timestamp_sample) - static_cast<std::int64_t>(now);
    const std::string problem = visual_odometry_problem(m);
    if (!problem.empty()) {
      if (vio_.invalid++ == 0)
        spdlog::warn("vehicle_visual_odometry: {} (EKF2 would not fuse it as sent)", problem);
      ++vio_.invalid_reasons[problem];
    }
  }

  void publish_truth(std::uint64_t k, std::uint64_t now_us) {
    const pf::sim::RigidBodyState& s = sim_.plant().state();
    const pf::sim::ActuatorInput& a = sim_.plant().applied();
    pf::msg::SimTruth t;
    t.vehicle_id(common_.vehicle);
    t.stamp_ns(now_us * 1000);
    t.step(k);
    t.position({s.position.x(), s.position.y(), s.position.z()});
    t.velocity({s.velocity.x(), s.velocity.y(), s.velocity.z()});
    t.orientation({s.orientation.w(), s.orientation.x(), s.orientation.y(), s.orientation.z()});
    t.omega_body({s.omega_body.x(), s.omega_body.y(), s.omega_body.z()});
    t.thrust(a.thrust);
    t.torque_body({a.torque_body.x(), a.torque_body.y(), a.torque_body.z()});
    truth_.write(t);
  }

  void publish_odometry(const NedState& s, std::uint64_t now) {
    VehicleOdometry m;
    m.timestamp = now;
    m.timestamp_sample = now;
    m.pose_frame = 1;  // NED
    m.position = f3(s.position_ned);
    m.q = f4(s.q_ned_frd);
    m.velocity_frame = 1;  // NED
    m.velocity = f3(s.velocity_ned);
    m.angular_velocity = f3(s.omega_frd);
    // A converged EKF2 with mocap: small, but not zero (zero reads as "unknown" to some consumers).
    m.position_variance = {1e-4f, 1e-4f, 1e-4f};
    m.orientation_variance = {1e-5f, 1e-5f, 1e-5f};
    m.velocity_variance = {1e-3f, 1e-3f, 1e-3f};
    if (odometry_.write(OpaqueSample{to_sample(encode(m, config_.release))}))
      ++published_["vehicle_odometry"];
  }

  void publish_attitude(const NedState& s, std::uint64_t now) {
    VehicleAttitude m;
    m.timestamp = now;
    m.timestamp_sample = now;
    m.q = f4(s.q_ned_frd);
    if (attitude_.write(OpaqueSample{to_sample(encode(m, config_.release))}))
      ++published_["vehicle_attitude"];
  }

  void publish_status(std::uint64_t now) {
    std::lock_guard lock(mutex_);
    publish_status_locked(now);
  }

  void publish_status_locked(std::uint64_t now) {
    const Commander& c = commander_;
    VehicleStatus m;
    m.timestamp = now;
    m.armed_time = c.armed_time_us();
    m.takeoff_time = c.takeoff_time_us();
    m.arming_state = c.arming_state();
    m.latest_arming_reason = c.latest_arming_reason();
    m.latest_disarming_reason = c.latest_disarming_reason();
    m.nav_state_timestamp = c.nav_state_timestamp_us();
    m.nav_state_user_intention = c.nav_state_user_intention();
    m.nav_state = c.nav_state();
    const std::uint32_t emulated = (1u << nav::kPosctl) | (1u << nav::kAutoLoiter) | (1u << nav::kDescend) |
                                   (1u << nav::kTermination) | (1u << nav::kOffboard) |
                                   (1u << nav::kAutoLand);
    m.valid_nav_states_mask = emulated;
    m.can_set_nav_states_mask = emulated;
    m.vehicle_type = 1;  // VEHICLE_TYPE_ROTARY_WING
    m.failsafe = c.failsafe();
    m.system_type = 2;  // MAV_TYPE_QUADROTOR
    m.system_id = config_.commander.system_id;
    m.component_id = config_.commander.component_id;
    m.safety_off = true;  // no safety switch
    m.power_input_valid = true;
    m.pre_flight_checks_pass = c.offboard_available(now);  // arming here needs the offboard signal
    published_version_ = c.version();
    if (status_.write(OpaqueSample{to_sample(encode(m, config_.release))})) ++published_["vehicle_status"];
  }

  void write_report(std::uint64_t now) {
    if (report_path_.empty()) return;
    nlohmann::json j;
    {
      std::lock_guard lock(mutex_);
      j = commander_json(commander_, now);
      j["process"] = kProcess;
      j["release"] = to_string(config_.release);
      j["namespace"] = config_.ns;
      j["system_id"] = config_.commander.system_id;
      j["domain"] = common_.domain;
      j["time_us"] = now;
      j["start_time_us"] = start_us_;
      nlohmann::json mismatches = nlohmann::json::object(), inputs = nlohmann::json::object();
      std::uint64_t total = 0;
      for (const auto& [topic, in] : inputs_) {
        total += in.layout_mismatches;
        inputs[topic] = {{"received", in.received}, {"expected_body_bytes", in.expected_body}};
        if (in.layout_mismatches > 0) {
          mismatches[topic] = {{"count", in.layout_mismatches},
                               {"last_body_bytes", in.last_mismatch_body},
                               {"expected_body_bytes", in.expected_body},
                               {"kind", in.last_mismatch}};
        }
      }
      j["inputs"] = inputs;
      j["layout_mismatches"] = mismatches;
      j["layout_mismatches_total"] = total;
      nlohmann::json reasons = nlohmann::json::object();
      for (const auto& [why, n] : vio_.invalid_reasons) reasons[why] = n;
      j["visual_odometry"] = {{"received", vio_.received},
                              {"rate_hz", vio_.rate.rate_hz(now)},
                              {"invalid", vio_.invalid},
                              {"invalid_reasons", reasons},
                              {"last_timestamp_sample_offset_us", vio_.last_sample_offset_us},
                              {"last_receive_time_us", vio_.last_receive_us}};
      const Allocation& a = sim_.last_allocation();
      const NedState s = sim_.state();
      j["vehicle"] = {{"position_ned", {s.position_ned.x(), s.position_ned.y(), s.position_ned.z()}},
                      {"velocity_ned", {s.velocity_ned.x(), s.velocity_ned.y(), s.velocity_ned.z()}},
                      {"motors", a.motors},
                      {"applied_thrust_n", a.applied.thrust_n},
                      {"applied_torque_frd",
                       {a.applied.torque_frd.x(), a.applied.torque_frd.y(), a.applied.torque_frd.z()}},
                      {"saturated_steps", saturated_steps_},
                      {"touchdowns", sim_.plant().touchdowns()},
                      {"max_touchdown_speed_mps", sim_.plant().max_touchdown_speed_mps()}};
      nlohmann::json published = nlohmann::json::object();
      for (const auto& [name, n] : published_) published[name] = n;
      j["published"] = published;
    }
    const std::string tmp = report_path_ + ".tmp";
    {
      std::ofstream out(tmp, std::ios::trunc);
      out << j.dump(2) << '\n';
      if (!out) {
        spdlog::error("cannot write the report {}", tmp);
        return;
      }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, report_path_, ec);
    if (ec) spdlog::error("cannot rename {} to {}: {}", tmp, report_path_, ec.message());
  }

  EmulatorConfig config_;
  pf::dds::CommonOptions common_;
  std::string report_path_;
  // Guards the commander, the simulated vehicle and every counter: DDS threads and the loop meet here.
  std::mutex mutex_;
  Commander commander_;
  VehicleSim sim_;
  std::map<std::string, InputStats> inputs_;
  VisualOdometryStats vio_;
  std::vector<VehicleCommandAck> pending_acks_;
  std::map<std::string, std::uint64_t> published_;
  std::uint64_t published_version_ = 0;
  std::uint64_t saturated_steps_ = 0;
  std::uint64_t start_us_ = 0;
  // Last, so the participant (and its callbacks) goes first; run() closes it explicitly too.
  pf::dds::Participant participant_;
  pf::dds::Writer<OpaqueSample> status_, odometry_, attitude_, ack_;
  pf::dds::Writer<pf::msg::SimTruth> truth_;
  std::vector<pf::dds::Reader<OpaqueSample>> readers_;
};

}  // namespace

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-px4-emulator: a PX4 flight controller (release 1.14 or 1.15) as seen over DDS through the Micro\n"
      "XRCE-DDS Agent, flying the simulated quadrotor. Loopback only.\n"
      "  reads:  rt/[NS/]fmu/in/offboard_control_mode, vehicle_thrust_setpoint, vehicle_torque_setpoint,\n"
      "          vehicle_command, vehicle_visual_odometry (px4_msgs, XCDR1; another layout is counted, not "
      "decoded)\n"
      "  writes: rt/[NS/]fmu/out/vehicle_status, vehicle_odometry, vehicle_attitude, vehicle_command_ack;\n"
      "          pf/sim/truth (ENU/FLU, for the simulated mocap and tests)\n"
      "Commander: offboard needs an OffboardControlMode with a true flag within COM_OF_LOSS_T; DO_SET_MODE\n"
      "(1, 6) -> OFFBOARD, ARM/DISARM (400), NAV_LAND (21), DO_FLIGHTTERMINATION (185), SET_NAV_STATE\n"
      "(100001); thrust/torque setpoints are held only while armed in OFFBOARD; signal loss in OFFBOARD\n"
      "-> failsafe (default AUTO_LAND, then auto-disarm after COM_DISARM_LAND on the ground).",
      kProcess};
  pf::dds::add_common_options(app, common);
  std::optional<std::string> ns, release;
  std::optional<double> duration;
  std::string report;
  app.add_option("--namespace", ns, "PX4 client namespace (topics rt/NS/fmu/...); overrides the config");
  app.add_option("--release", release, "px4_msgs layouts: v1.15 | v1.14 (overrides the config)")
      ->check(CLI::IsMember({"v1.15", "v1.14"}));
  app.add_option("--report", report, "JSON report, rewritten every report_period_s and at exit")
      ->type_name("FILE");
  app.add_option("--duration", duration, "Stop after this many seconds (0: until SIGINT/SIGTERM)");
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main(kProcess, [&] {
    pf::dds::setup_logging(kProcess, common.log_level);
    EmulatorConfig config = load_emulator_config(common.config_path);
    if (ns) config.ns = *ns;
    if (release) config.release = *parse_release(*release);
    if (duration) config.duration_s = *duration;
    Emulator emulator(config, common, report);
    return emulator.run();
  });
}

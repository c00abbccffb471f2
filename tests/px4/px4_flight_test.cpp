// Flights and offboard rules through pf-px4-bridge and pf-px4-emulator (an independent PX4 over
// DDS), in realtime: asserted on what the stack publishes (the observer), on the emulator's own
// report (PX4's side of the story: what it received, when, on its own clock) and on the logs.
// Time windows are generous (a loaded 2-core machine). DDS domains 214..222.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "realtime_stack.hpp"
#include "test_files.hpp"
#include "tools/flight_report/csv_table.hpp"

namespace pf::test {
namespace {

using namespace rt;
using nlohmann::json;
using pf::report::CsvTable;

constexpr double kDurationS = 120.0;
constexpr const char* kControllerConfig = "failsafe: {pose_timeout_s: 0.3, imu_timeout_s: 0.3}\n";

json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return json();
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return json();  // caught between the emulator's write and rename: the next read has it
  }
}

// The stack without pf-plant: pf-px4-bridge is the vehicle, pf-px4-emulator the drone.
class Px4Flight {
 public:
  struct Options {
    std::string mission = "hover";
    std::vector<std::string> emulator_args;
    std::string bridge_yaml;    // pf-px4-bridge --config text; empty: the shipped px4_bridge.yaml
    std::string emulator_yaml;  // pf-px4-emulator --config text; empty: its defaults
    bool with_mocap = true;
    bool with_emulator = true;
  };
  Px4Flight(const std::string& name, int domain, Options o)
      : dir_(fresh_dir("px4-" + name)), observer_(domain), domain_(domain), options_(std::move(o)) {
    write_file(dir_ / "controller.yaml", kControllerConfig);
    StackOptions s;
    s.dir = dir_;
    s.bin_dir = std::filesystem::path(bin(""));
    s.domain = domain;
    s.mission = options_.mission;
    s.controller_config = (dir_ / "controller.yaml").string();
    s.services = {Service::Controller, Service::Setpoint, Service::Logger};
    if (options_.with_mocap) s.services.push_back(Service::Mocap);
    stack_ = std::make_unique<RealtimeStack>(s);
    std::string bridge = read_file(source("services/px4_bridge/px4_bridge.yaml"));
    write_file(dir_ / "bridge.yaml", options_.bridge_yaml.empty() ? bridge : options_.bridge_yaml);
  }
  ~Px4Flight() {
    if (stack_) stack_->stop_all(Seconds(10.0));
  }

  void start() {
    if (options_.with_emulator) {
      std::vector<std::string> args = {
          bin("pf-px4-emulator"), "--domain",   std::to_string(domain_),   "--report",
          report_path(),          "--duration", std::to_string(kDurationS)};
      if (!options_.emulator_yaml.empty()) {
        write_file(dir_ / "emulator.yaml", options_.emulator_yaml);
        args.insert(args.end(), {"--config", (dir_ / "emulator.yaml").string()});
      }
      args.insert(args.end(), options_.emulator_args.begin(), options_.emulator_args.end());
      ASSERT_TRUE(emulator_.spawn(args, dir_ / "emulator.log"));
    }
    ASSERT_TRUE(bridge_.spawn({bin("pf-px4-bridge"), "--config", (dir_ / "bridge.yaml").string(), "--domain",
                               std::to_string(domain_)},
                              dir_ / "bridge.log"));
    std::string error;
    ASSERT_TRUE(stack_->start_all(&error)) << error;
  }
  void start_and_arm() {
    ASSERT_NO_FATAL_FAILURE(start());
    std::string out;
    ASSERT_EQ(stack_->arm(60.0, &out), 0) << out << "\nbridge log:\n" << bridge_log();
  }
  // `killed`: services the test itself killed, whose end is not judged.
  void stop(const std::set<Service>& killed = {}) {
    const auto stopped = stack_->stop_all(Seconds(20.0));
    for (const auto& [service, st] : stopped)
      if (!killed.count(service)) {
        EXPECT_TRUE(exited_zero(st)) << name(service) << ": " << describe_status(st);
      }
    for (Process* p : {&bridge_, &emulator_}) {
      if (p->pid() <= 0) continue;
      p->signal(SIGCONT);  // a test may have stopped it
      p->signal(SIGTERM);
      const auto st = p->wait(Seconds(10.0));
      ASSERT_TRUE(st);
      EXPECT_TRUE(exited_zero(st)) << p->log() << ": " << describe_status(*st);
    }
  }

  std::string report_path() const { return (dir_ / "emulator.json").string(); }
  json report() const { return read_json(report_path()); }
  // Waits until the emulator's report satisfies `done`.
  bool wait_report(const std::function<bool(const json&)>& done, Seconds timeout) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    while (Clock::now() < end) {
      const json r = report();
      if (!r.is_null() && done(r)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  bool wait_log(Process& p, const std::string& text, Seconds timeout) {
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    while (Clock::now() < end) {
      if (read_file(p.log()).find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }
  std::string bridge_log() const { return read_file(dir_ / "bridge.log"); }
  CsvTable table(const std::string& file) const {
    return CsvTable::load((dir_ / "logger-1" / file).string());
  }
  Observer& observer() { return observer_; }
  RealtimeStack& stack() { return *stack_; }
  Process& bridge() { return bridge_; }
  Process& emulator() { return emulator_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  Observer observer_;
  int domain_;
  Options options_;
  std::unique_ptr<RealtimeStack> stack_;
  Process emulator_, bridge_;
};

bool hovering(const Snapshot& s) { return s.truth && s.truth->position()[2] > 0.9; }

// Offboard rules on one flight: no thrust or torque before PX4 reported armed in OFFBOARD, then a
// hover; the bridge frozen (SIGSTOP) -> PX4 leaves OFFBOARD on its own clock once the heartbeat is
// older than COM_OF_LOSS_T, lands; the bridge, resumed, does not re-enter OFFBOARD by itself.
TEST(Px4Flight, OffboardOnlyWhenPx4ReportsItAndLostHeartbeatEndsIt) {
  Px4Flight flight("heartbeat", 214, {});
  ASSERT_NO_FATAL_FAILURE(flight.start_and_arm());
  auto& obs = flight.observer();
  ASSERT_TRUE(obs.wait_for(hovering, Seconds(30))) << "no take-off\n" << flight.bridge_log();
  obs.reset_watch(Seconds(3.0));
  std::this_thread::sleep_for(std::chrono::seconds(6));
  const Watch hover = obs.watch();
  json r = flight.report();
  ASSERT_FALSE(r.is_null());
  std::cout << "hover through bridge + emulator: max distance " << hover.max_distance_m << " m over "
            << hover.distance_samples << " samples; setpoints applied by PX4 " << r["setpoints"]["applied"]
            << ", ignored (not armed in OFFBOARD) " << r["setpoints"]["ignored_not_offboard_armed"] << "\n";
  EXPECT_LT(hover.max_distance_m, 0.1);
  EXPECT_GT(r["setpoints"]["applied"].get<uint64_t>(), 1000u);
  EXPECT_EQ(r["setpoints"]["ignored_not_offboard_armed"].get<uint64_t>(), 0u)
      << "the bridge sent setpoints before PX4 reported armed in OFFBOARD";
  ASSERT_EQ(r["offboard"]["entries"].size(), 1u);

  const uint64_t stopped_us = wall_ns() / 1000;
  ASSERT_TRUE(flight.bridge().signal(SIGSTOP));
  ASSERT_TRUE(flight.wait_report([](const json& j) { return !j["offboard"]["exits"].empty(); }, Seconds(10)))
      << "PX4 never left OFFBOARD";
  r = flight.report();
  const json exit = r["offboard"]["exits"][0];
  const double age = exit["heartbeat_age_s"].get<double>();
  const double after_stop = (exit["time_us"].get<uint64_t>() - static_cast<double>(stopped_us)) * 1e-6;
  std::cout << "heartbeat stopped: PX4 left OFFBOARD " << after_stop << " s after the SIGSTOP, heartbeat age "
            << age << " s (COM_OF_LOSS_T 1.0 s), to " << exit["to_nav_state_name"] << "\n";
  EXPECT_GE(age, 1.0);
  EXPECT_LT(age, 1.0 + 0.5);
  EXPECT_GT(after_stop, 0.9);
  EXPECT_LT(after_stop, 3.0);
  // PX4's failsafe brings it down and disarms; the resumed bridge says why and stays out.
  ASSERT_TRUE(flight.bridge().signal(SIGCONT));
  ASSERT_TRUE(
      obs.wait_for([](const Snapshot& s) { return s.truth && s.truth->position()[2] < 0.02; }, Seconds(30)))
      << "PX4's failsafe did not land";
  ASSERT_TRUE(flight.wait_log(flight.bridge(), "PX4 left OFFBOARD", Seconds(10))) << flight.bridge_log();
  ASSERT_TRUE(obs.wait_for(
      [](const Snapshot& s) { return s.vehicle && s.vehicle->arming() != pf::msg::ARMING_ARMED; },
      Seconds(10)))
      << "the bridge's vehicle status still says armed";
  std::this_thread::sleep_for(std::chrono::seconds(3));
  r = flight.report();
  EXPECT_EQ(r["offboard"]["entries"].size(), 1u) << "OFFBOARD re-entered without a new ARM";
  EXPECT_TRUE(flight.stack().dead().empty());
  ASSERT_NO_FATAL_FAILURE(flight.stop());
}

// Commands stop (the controller is killed): the bridge stops the setpoints and asks PX4 to land
// within its command timeout; PX4 lands.
TEST(Px4Flight, ControllerKilledBridgeStopsSetpointsAndRequestsTheFailsafe) {
  Px4Flight flight("controller-kill", 215, {});
  ASSERT_NO_FATAL_FAILURE(flight.start_and_arm());
  auto& obs = flight.observer();
  ASSERT_TRUE(obs.wait_for(hovering, Seconds(30))) << "no take-off\n" << flight.bridge_log();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const uint64_t killed_us = wall_ns() / 1000;
  ASSERT_TRUE(flight.stack().process(Service::Controller).signal(SIGKILL));
  ASSERT_TRUE(flight.wait_report(
      [](const json& j) {
        for (const auto& c : j["commands"]["log"])
          if (c["command"] == 21) return true;
        return false;
      },
      Seconds(10)))
      << "no NAV_LAND reached PX4\n"
      << flight.bridge_log();
  const json r = flight.report();
  json land;
  for (const auto& c : r["commands"]["log"])
    if (c["command"] == 21) land = c;
  const double after = (land["time_us"].get<uint64_t>() - static_cast<double>(killed_us)) * 1e-6;
  const uint64_t applied_then = r["setpoints"]["applied"].get<uint64_t>();
  std::cout << "controller killed: NAV_LAND reached PX4 " << after << " s later (result "
            << land["result_name"] << ")\n";
  EXPECT_EQ(land["result"].get<int>(), 0);
  EXPECT_LT(after, 1.0);  // command timeout 0.05 s + the bridge's 5 ms loop, with room for a loaded machine
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_EQ(flight.report()["setpoints"]["applied"].get<uint64_t>(), applied_then)
      << "setpoints kept flowing";
  ASSERT_TRUE(
      obs.wait_for([](const Snapshot& s) { return s.truth && s.truth->position()[2] < 0.02; }, Seconds(30)))
      << "PX4 did not land";
  EXPECT_NE(flight.bridge_log().find("passiflight commands lost"), std::string::npos);
  ASSERT_NO_FATAL_FAILURE(flight.stop({Service::Controller}));
}

// ARM is refused, with the reason, while the controller's inputs are stale (no mocap) and while
// PX4 is not heard; PX4 is never asked for anything.
TEST(Px4Flight, ArmRefusedWithStaleInputsAndWithoutPx4) {
  {
    Px4Flight::Options o;
    o.with_mocap = false;
    Px4Flight flight("arm-no-mocap", 216, o);
    ASSERT_NO_FATAL_FAILURE(flight.start());
    std::this_thread::sleep_for(std::chrono::seconds(3));
    std::string out;
    EXPECT_NE(flight.stack().arm(3.0, &out), 0);
    std::cout << "ARM without mocap: " << out;
    EXPECT_NE(out.find("controller not ready"), std::string::npos) << out;
    const json r = flight.report();
    EXPECT_EQ(r["commands"]["received"].get<uint64_t>(), 0u);
    ASSERT_NO_FATAL_FAILURE(flight.stop());
  }
  {
    Px4Flight::Options o;
    o.with_emulator = false;
    Px4Flight flight("arm-no-px4", 217, o);
    ASSERT_NO_FATAL_FAILURE(flight.start());
    std::this_thread::sleep_for(std::chrono::seconds(3));
    std::string out;
    EXPECT_NE(flight.stack().arm(3.0, &out), 0);
    std::cout << "ARM without PX4: " << out;
    EXPECT_NE(out.find("no vehicle_status from PX4"), std::string::npos) << out;
    ASSERT_NO_FATAL_FAILURE(flight.stop());
  }
}

// A PX4 on another firmware line: its 71-byte v1.14 vehicle_status (72 with the RTPS padding a
// reader sees) is counted and reported by the v1.15 bridge, never misread, and the bridge will not
// arm on it.
TEST(Px4Flight, SampleOfAnotherReleasesLayoutIsCountedNotMisread) {
  Px4Flight::Options o;
  o.emulator_args = {"--release", "v1.14"};
  Px4Flight flight("release-mismatch", 218, o);
  ASSERT_NO_FATAL_FAILURE(flight.start());
  ASSERT_TRUE(flight.wait_log(flight.bridge(), "72-byte body, the v1.15 layout has 82", Seconds(20)))
      << flight.bridge_log();
  ASSERT_TRUE(flight.wait_log(flight.bridge(), "sample(s) not in the v1.15 layout so far", Seconds(10)));
  auto& obs = flight.observer();
  EXPECT_TRUE(obs.wait_for(
      [](const Snapshot& s) {
        auto it = s.health.find("pf-px4-bridge");
        return it != s.health.end() &&
               it->second.detail().to_string().find("not in the v1.15 layout") != std::string::npos;
      },
      Seconds(10)));
  std::string out;
  EXPECT_NE(flight.stack().arm(3.0, &out), 0);
  EXPECT_NE(out.find("no vehicle_status from PX4"), std::string::npos) << out;
  ASSERT_NO_FATAL_FAILURE(flight.stop());
}

TEST(Px4Flight, BadAirframeIsRefusedAtStartNamingTheKey) {
  const auto dir = fresh_dir("px4-bad-airframe");
  struct Case {
    std::string yaml, expect;
  };
  const std::vector<Case> cases = {
      {"airframe: {arm_length_m: 0.18, yaw_moment_ratio_m: 0.016}\n", "airframe.max_thrust_per_rotor_n"},
      {"airframe: {arm_length_m: -1, max_thrust_per_rotor_n: 2.5, yaw_moment_ratio_m: 0.016}\n",
       "arm_length_m"},
      {"airframe: {arm_length_m: 0.18, max_thrust_per_rotor_n: 0.5, yaw_moment_ratio_m: 0.016}\n",
       "cannot hover"},
  };
  for (const auto& c : cases) {
    write_file(dir / "b.yaml", c.yaml);
    const int rc =
        run_program({bin("pf-px4-bridge"), "--config", (dir / "b.yaml").string(), "--domain", "219"},
                    dir / "out", dir / "err", Seconds(30));
    const std::string err = read_file(dir / "err");
    EXPECT_EQ(rc, 1) << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line: " << err;
  }
}

// What the bridge offers on PX4's side, as discovery reports it: exactly PX4's topic and type
// names, best-effort readers on /fmu/out, and pf-topic list shows them.
class Discovered final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  struct Endpoint {
    std::string topic, type;
    bool reliable = false;
    bool transient_local = false;
  };
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    const auto& d = info.info;
    std::lock_guard lock(mutex_);
    writers_[d.topicName().to_string()] = {
        d.topicName().to_string(), d.typeName().to_string(),
        d.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS,
        d.m_qos.m_durability.kind == eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS};
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    const auto& d = info.info;
    std::lock_guard lock(mutex_);
    readers_[d.topicName().to_string()] = {
        d.topicName().to_string(), d.typeName().to_string(),
        d.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS,
        d.m_qos.m_durability.kind == eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS};
  }
  std::map<std::string, Endpoint> writers() const {
    std::lock_guard lock(mutex_);
    return writers_;
  }
  std::map<std::string, Endpoint> readers() const {
    std::lock_guard lock(mutex_);
    return readers_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Endpoint> writers_, readers_;
};

TEST(Px4Flight, BridgeOffersExactlyPx4sNamesTypesAndQos) {
  const int domain = 220;
  const auto dir = fresh_dir("px4-discovery");
  Discovered discovered;
  pf::dds::Participant participant(domain, "px4-audit");
  participant.native()->set_listener(&discovered);
  Process bridge;
  ASSERT_TRUE(bridge.spawn({bin("pf-px4-bridge"), "--config", source("services/px4_bridge/px4_bridge.yaml"),
                            "--domain", std::to_string(domain)},
                           dir / "bridge.log"));
  const std::map<std::string, std::string> to_px4 = {
      {"rt/fmu/in/offboard_control_mode", "px4_msgs::msg::dds_::OffboardControlMode_"},
      {"rt/fmu/in/vehicle_thrust_setpoint", "px4_msgs::msg::dds_::VehicleThrustSetpoint_"},
      {"rt/fmu/in/vehicle_torque_setpoint", "px4_msgs::msg::dds_::VehicleTorqueSetpoint_"},
      {"rt/fmu/in/vehicle_command", "px4_msgs::msg::dds_::VehicleCommand_"},
      {"rt/fmu/in/vehicle_visual_odometry", "px4_msgs::msg::dds_::VehicleOdometry_"}};
  const std::map<std::string, std::string> from_px4 = {
      {"rt/fmu/out/vehicle_status", "px4_msgs::msg::dds_::VehicleStatus_"},
      {"rt/fmu/out/vehicle_command_ack", "px4_msgs::msg::dds_::VehicleCommandAck_"},
      {"rt/fmu/out/vehicle_odometry", "px4_msgs::msg::dds_::VehicleOdometry_"}};
  auto px4_side = [](const std::map<std::string, Discovered::Endpoint>& all) {
    std::map<std::string, Discovered::Endpoint> out;
    for (const auto& [topic, e] : all)
      if (topic.rfind("rt/", 0) == 0) out[topic] = e;
    return out;
  };
  const auto end = Clock::now() + Seconds(20);
  while (Clock::now() < end && (px4_side(discovered.writers()).size() < to_px4.size() ||
                                px4_side(discovered.readers()).size() < from_px4.size()))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // anything extra would show by now
  const auto writers = px4_side(discovered.writers());
  const auto readers = px4_side(discovered.readers());
  ASSERT_EQ(writers.size(), to_px4.size());
  ASSERT_EQ(readers.size(), from_px4.size());
  for (const auto& [topic, type] : to_px4) {
    ASSERT_TRUE(writers.count(topic)) << topic;
    EXPECT_EQ(writers.at(topic).type, type);
    EXPECT_FALSE(writers.at(topic).reliable) << topic;  // PX4's readers are best effort anyway
  }
  for (const auto& [topic, type] : from_px4) {
    ASSERT_TRUE(readers.count(topic)) << topic;
    EXPECT_EQ(readers.at(topic).type, type);
    EXPECT_FALSE(readers.at(topic).reliable) << topic << ": a reliable reader never matches PX4's writers";
    EXPECT_FALSE(readers.at(topic).transient_local) << topic;
  }
  const int rc = run_program({bin("pf-topic"), "list", "--domain", std::to_string(domain), "--wait", "3"},
                             dir / "list.out", dir / "list.err", Seconds(30));
  EXPECT_EQ(rc, 0);
  const std::string listed = read_file(dir / "list.out");
  for (const auto& [topic, type] : to_px4) {
    EXPECT_NE(listed.find(topic), std::string::npos) << listed;
    EXPECT_NE(listed.find(type), std::string::npos) << listed;
  }
  for (const auto& [topic, type] : from_px4) EXPECT_NE(listed.find(topic), std::string::npos) << listed;
  participant.native()->set_listener(nullptr);
  bridge.signal(SIGTERM);
  EXPECT_TRUE(exited_zero(bridge.wait(Seconds(10))));
}

// A square that starts once the vehicle hovers: hold (0, 0, 1) for 8 s, then a 1 m corner every 4 s.
constexpr const char* kSquareMission =
    "name: late-square\nduration_s: 26\nwaypoints:\n  - {t: 0, position: [0, 0, 1]}\n"
    "  - {t: 8, position: [1, 0, 1]}\n  - {t: 12, position: [1, 1, 1]}\n  - {t: 16, position: [0, 1, 1]}\n"
    "  - {t: 20, position: [0, 0, 1]}\n";

// Per-axis IAE [m s] of the position error, from the first status with the first corner in force,
// over 16 s; and the largest tilt of the recorded truth over the same window.
struct SquareResult {
  std::array<double, 3> iae{NAN, NAN, NAN};
  double max_tilt_deg = NAN;
  uint64_t saturated_steps = 0;  // PX4 flights: steps with a motor clipped (the emulator's report)
};

SquareResult square_result(const CsvTable& status, const CsvTable& truth) {
  SquareResult out;
  const auto c_stamp = status.column("stamp_ns"), c_x = status.column("reference_position_x");
  const std::array<std::size_t, 3> c_e = {status.column("position_error_x"),
                                          status.column("position_error_y"),
                                          status.column("position_error_z")};
  std::optional<uint64_t> start, previous;
  std::array<double, 3> iae{0.0, 0.0, 0.0};
  uint64_t end_ns = 0;
  for (std::size_t i = 0; i < status.rows(); ++i) {
    const uint64_t t = status.integer(i, c_stamp);
    if (!start && status.number(i, c_x) == 1.0) start = t;
    if (!start) continue;
    if (t > *start + 16'000'000'000ull) break;
    if (previous && t > *previous)
      for (int a = 0; a < 3; ++a)
        iae[a] += std::abs(status.number(i, c_e[a])) * static_cast<double>(t - *previous) * 1e-9;
    previous = t;
    end_ns = t;
  }
  if (!start) return out;
  out.iae = iae;
  double tilt = 0.0;
  const auto t_stamp = truth.column("stamp_ns");
  const std::array<std::size_t, 4> c_q = {truth.column("orientation_w"), truth.column("orientation_x"),
                                          truth.column("orientation_y"), truth.column("orientation_z")};
  for (std::size_t i = 0; i < truth.rows(); ++i) {
    const uint64_t t = truth.integer(i, t_stamp);
    if (t < *start || t > end_ns) continue;
    tilt = std::max(tilt, tilt_deg({truth.number(i, c_q[0]), truth.number(i, c_q[1]), truth.number(i, c_q[2]),
                                    truth.number(i, c_q[3])}));
  }
  out.max_tilt_deg = tilt;
  return out;
}

template <class Flight>
SquareResult fly_square(Flight& flight) {
  flight.start_and_arm();
  if (::testing::Test::HasFatalFailure()) return {};
  auto& obs = flight.observer();
  const bool started = obs.wait_for(
      [](const Snapshot& s) { return s.controller && s.controller->reference_position()[0] == 1.0; },
      Seconds(60));
  EXPECT_TRUE(started) << "the square never started";
  const bool back = started && obs.wait_for(
                                   [](const Snapshot& s) {
                                     return s.controller && s.controller->reference_position()[0] == 0.0 &&
                                            s.controller->reference_position()[1] == 0.0 &&
                                            s.setpoint_changed_at &&
                                            Clock::now() - *s.setpoint_changed_at > Seconds(3.5);
                                   },
                                   Seconds(60));
  EXPECT_TRUE(back) << "the square was not flown to its end";
  EXPECT_TRUE(flight.stack().dead().empty());
  flight.stop();
  SquareResult result =
      square_result(flight.table("pf_controller_status.csv"), flight.table("pf_sim_truth.csv"));
  if constexpr (std::is_same_v<Flight, Px4Flight>)
    result.saturated_steps = flight.report()["vehicle"]["saturated_steps"].template get<uint64_t>();
  return result;
}

// The sim backend in the same conditions: pf-plant instead of bridge + emulator.
class SimFlight {
 public:
  SimFlight(int domain, const std::string& mission) : dir_(fresh_dir("px4-square-sim")), observer_(domain) {
    write_file(dir_ / "controller.yaml", kControllerConfig);
    StackOptions o;
    o.dir = dir_;
    o.bin_dir = std::filesystem::path(bin(""));
    o.domain = domain;
    o.mission = mission;
    o.controller_config = (dir_ / "controller.yaml").string();
    o.plant_duration_s = kDurationS;
    stack_ = std::make_unique<RealtimeStack>(o);
  }
  ~SimFlight() { stack_->stop_all(Seconds(10.0)); }
  void start_and_arm() {
    std::string error;
    ASSERT_TRUE(stack_->start_all(&error)) << error;
    std::string out;
    ASSERT_EQ(stack_->arm(60.0, &out), 0) << out;
  }
  void stop() {
    for (const auto& [service, st] : stack_->stop_all(Seconds(20.0)))
      EXPECT_TRUE(exited_zero(st)) << name(service) << ": " << describe_status(st);
  }
  CsvTable table(const std::string& file) const {
    return CsvTable::load((dir_ / "logger-1" / file).string());
  }
  Observer& observer() { return observer_; }
  RealtimeStack& stack() { return *stack_; }

 private:
  std::filesystem::path dir_;
  Observer observer_;
  std::unique_ptr<RealtimeStack> stack_;
};

TEST(Px4Flight, SquareThroughBridgeAndEmulatorTracksLikeTheSimBackend) {
  const auto mission_dir = fresh_dir("px4-square-mission");
  write_file(mission_dir / "late_square.yaml", kSquareMission);
  const std::string mission = (mission_dir / "late_square.yaml").string();
  SquareResult sim, px4;
  {
    SimFlight flight(221, mission);
    sim = fly_square(flight);
  }
  {
    // The direct simulation has no motors: it applies whatever the controller asks. At the corners
    // the lab profile asks for up to 1 N m with 9 N of thrust, which the shipped airframe's motors
    // (4 x 2.5 N at 0.18 m) cannot all give, and the clipped thrust shows in z. So that the two
    // flights differ only by the bridge and the emulated PX4, both sides get an airframe whose
    // motors cover that envelope (same constants in both configs: the bridge normalises with
    // them, the emulator's allocation undoes it).
    const std::string airframe = "{arm_length_m: 0.4, max_thrust_per_rotor_n: 6.0, yaw_moment_ratio_m: 0.02}";
    Px4Flight::Options o;
    o.mission = mission;
    o.bridge_yaml = "airframe: " + airframe + "\n";
    o.emulator_yaml = "airframe: {arm_length_m: 0.4, rotor_max_thrust_n: 6.0, yaw_moment_ratio_m: 0.02}\n";
    Px4Flight flight("square", 222, o);
    px4 = fly_square(flight);
  }
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a) {
    std::cout << "square IAE " << axes[a] << ": sim " << sim.iae[a] << " m s, px4 " << px4.iae[a] << " m s ("
              << 100.0 * (px4.iae[a] / sim.iae[a] - 1.0) << " %)\n";
  }
  std::cout << "motor saturation in the PX4 flight: " << px4.saturated_steps << " steps\n";
  std::cout << "max tilt: sim " << sim.max_tilt_deg << " deg, px4 " << px4.max_tilt_deg
            << " deg (limit 60)\n";
  for (int a = 0; a < 3; ++a) {
    ASSERT_TRUE(std::isfinite(sim.iae[a]) && std::isfinite(px4.iae[a]));
    EXPECT_NEAR(px4.iae[a] / sim.iae[a], 1.0, 0.05) << axes[a];
  }
  EXPECT_LT(px4.max_tilt_deg, 60.0);
  EXPECT_EQ(px4.saturated_steps, 0u) << "the comparison assumes motors that never clip";
}

}  // namespace
}  // namespace pf::test

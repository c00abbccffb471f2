// Flights and offboard rules through pf-px4-bridge and pf-px4-emulator (an independent PX4 over
// DDS), in realtime: asserted on what the stack publishes (the observer), on the emulator's own
// report (PX4's side of the story: what it received, when, on its own clock) and on the logs.
// Time windows are generous (a loaded 2-core machine). DDS domains 214..220.
#include "px4_flight.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace pf::test::px4 {
namespace {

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
  // The bridge's vehicle status carries PX4's own view.
  const auto flying = obs.snapshot().vehicle;
  ASSERT_TRUE(flying);
  EXPECT_EQ(flying->autopilot().to_string(), "px4 v1.15");
  EXPECT_TRUE(flying->autopilot_heard());
  EXPECT_TRUE(flying->autopilot_armed());
  EXPECT_EQ(flying->autopilot_mode(), 14);
  EXPECT_EQ(flying->autopilot_mode_name().to_string(), "OFFBOARD");
  EXPECT_EQ(flying->bridge_state().to_string(), "offboard");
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
  EXPECT_TRUE(obs.wait_for(
      [](const Snapshot& s) {
        return s.vehicle && s.vehicle->autopilot_mode_name().to_string() == "AUTO_LAND" &&
               s.vehicle->autopilot_failsafe();
      },
      Seconds(10)))
      << "the vehicle status does not show PX4's failsafe landing";
  ASSERT_TRUE(
      obs.wait_for([](const Snapshot& s) { return s.truth && s.truth->position()[2] < 0.02; }, Seconds(30)))
      << "PX4's failsafe did not land";
  // Which it notices first depends on what the resumed threads run first: PX4's new mode, or the
  // silence while it was stopped. Either way it says so and stops the setpoints.
  ASSERT_TRUE(flight.wait_log(flight.bridge(), "setpoints stopped", Seconds(10))) << flight.bridge_log();
  const std::string resumed = flight.bridge_log();
  EXPECT_TRUE(resumed.find("PX4 left OFFBOARD") != std::string::npos ||
              resumed.find("PX4 silent") != std::string::npos)
      << resumed;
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
  for (const auto& c : r["commands"]["log"]) {
    if (c["command"] != 21) continue;
    ASSERT_GE(c["time_us"].get<uint64_t>(), killed_us)
        << "a NAV_LAND before the kill: the hover was not clean\n"
        << flight.bridge_log();
    if (land.is_null()) land = c;
  }
  const double after = (land["time_us"].get<uint64_t>() - static_cast<double>(killed_us)) * 1e-6;
  const uint64_t applied_then = r["setpoints"]["applied"].get<uint64_t>();
  std::cout << "controller killed: NAV_LAND reached PX4 " << after << " s later (result "
            << land["result_name"] << ")\n";
  EXPECT_EQ(land["result"].get<int>(), 0);
  EXPECT_LT(after, kTestCommandTimeoutS + 0.5);  // the timeout + the bridge's 5 ms loop, with room for load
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

}  // namespace
}  // namespace pf::test::px4

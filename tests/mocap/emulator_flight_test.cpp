// Realtime flights closed through the real mocap wire protocols: pf-mocap-emulator serves the
// plant's truth as NatNet or VRPN on 127.0.0.1, pf-mocap's client reads it back, and the
// controller flies on those poses. Asserted on what the stack publishes (the observer) and on the
// recording; time windows are generous (a loaded 2-core machine). DDS domains 207..213.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "mocap/replay_source.hpp"
#include "realtime_stack.hpp"
#include "test_files.hpp"
#include "tools/flight_report/csv_table.hpp"

namespace pf::test {
namespace {

using namespace rt;
using pf::report::CsvTable;

constexpr double kPlantDurationS = 120.0;
constexpr const char* kControllerConfig = "failsafe: {pose_timeout_s: 0.3, imu_timeout_s: 0.3}\n";
constexpr double kHoverLimitM = 0.1;

struct Protocol {
  std::string name;  // natnet | vrpn
  std::string axes;  // the emulated system's axes (pf-mocap is told the same)
};

std::string mocap_yaml(const Protocol& p, int port) {
  std::string yaml = "type: " + p.name + "\nclock: realtime\naxes: " + p.axes +
                     "\nbodies: [{name: quad, vehicle: 1}]\nreconnect_period_s: 0.5\n";
  if (p.name == "natnet") yaml += "natnet: {server: 127.0.0.1, command_port: " + std::to_string(port) + "}\n";
  if (p.name == "vrpn") yaml += "vrpn: {host: 127.0.0.1, port: " + std::to_string(port) + "}\n";
  return yaml;
}

// The stack with pf-mocap on `protocol` (or the sim backend when empty) and its emulator.
class ProtocolFlight {
 public:
  ProtocolFlight(const std::string& name, int domain, std::optional<Protocol> protocol,
                 const std::string& mission, std::vector<std::string> emulator_args = {})
      : dir_(fresh_dir("mocap-" + name)), observer_(domain), protocol_(protocol), domain_(domain) {
    write_file(dir_ / "controller.yaml", kControllerConfig);
    StackOptions o;
    o.dir = dir_;
    o.bin_dir = std::filesystem::path(bin(""));
    o.domain = domain;
    o.mission = mission;
    o.controller_config = (dir_ / "controller.yaml").string();
    o.plant_duration_s = kPlantDurationS;
    if (protocol_) {
      // A port per domain, so parallel tests never meet.
      port_ = 20000 + domain;
      write_file(dir_ / "mocap.yaml", mocap_yaml(*protocol_, port_));
      o.mocap_config = (dir_ / "mocap.yaml").string();
      emulator_args_ = {bin("pf-mocap-emulator"),
                        protocol_->name,
                        "--port",
                        std::to_string(port_),
                        "--axes",
                        protocol_->axes,
                        "--body",
                        "quad:1",
                        "--domain",
                        std::to_string(domain)};
      emulator_args_.insert(emulator_args_.end(), emulator_args.begin(), emulator_args.end());
    }
    stack_ = std::make_unique<RealtimeStack>(o);
  }
  ~ProtocolFlight() {
    if (stack_) stack_->stop_all(Seconds(10.0));
  }

  void start_and_arm() {
    if (protocol_) {
      ASSERT_TRUE(emulator_.spawn(emulator_args_, dir_ / "emulator.log"));
    }
    std::string error;
    ASSERT_TRUE(stack_->start_all(&error)) << error;
    std::string out;
    ASSERT_EQ(stack_->arm(60.0, &out), 0) << out << "\nmocap log:\n" << stack_->log_text(Service::Mocap);
  }

  void stop() {
    const auto stopped = stack_->stop_all(Seconds(20.0));
    for (const auto& [service, st] : stopped)
      EXPECT_TRUE(exited_zero(st)) << name(service) << ": " << describe_status(st);
    if (protocol_) {
      emulator_.signal(SIGTERM);
      const auto st = emulator_.wait(Seconds(10.0));
      ASSERT_TRUE(st);
      EXPECT_TRUE(exited_zero(st)) << describe_status(*st);
    }
  }

  CsvTable table(const std::string& file) const {
    return CsvTable::load((dir_ / "logger-1" / file).string());
  }
  Observer& observer() { return observer_; }
  RealtimeStack& stack() { return *stack_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  Observer observer_;
  std::optional<Protocol> protocol_;
  int domain_;
  int port_ = 0;
  std::vector<std::string> emulator_args_;
  std::unique_ptr<RealtimeStack> stack_;
  Process emulator_;
};

// Hover on poses that went through the protocol; then the emulator falls silent: the controller's
// failsafe engages, recorded, and the vehicle comes down.
void hover_then_silence(const Protocol& p, int domain) {
  ProtocolFlight flight(p.name + "-hover", domain, p, "hover", {"--stop-after", "12"});
  ASSERT_NO_FATAL_FAILURE(flight.start_and_arm());
  auto& obs = flight.observer();
  ASSERT_TRUE(
      obs.wait_for([](const Snapshot& s) { return s.truth && s.truth->position()[2] > 0.9; }, Seconds(30)))
      << "no take-off";
  obs.reset_watch(Seconds(3.0));
  const auto failsafe = obs.probe_controller(
      [](const pf::msg::ControllerStatus& c) { return c.mode() == pf::msg::MODE_FAILSAFE; });
  ASSERT_TRUE(obs.wait_fired(failsafe, Seconds(40))) << "no failsafe after the emulator stopped";
  const Watch hover = obs.watch();
  const Snapshot at_failsafe = obs.snapshot();
  std::cout << p.name << " (" << p.axes << ") hover: max distance from the set-point " << hover.max_distance_m
            << " m over " << hover.distance_samples << " samples; failsafe: " << hover.first_failsafe_reason
            << "\n";
  EXPECT_GT(hover.distance_samples, 500u);
  EXPECT_LT(hover.max_distance_m, kHoverLimitM);
  EXPECT_NE(hover.first_failsafe_reason.find("pose lost"), std::string::npos) << hover.first_failsafe_reason;
  // It comes down: on the ground within the descent's time (1 m at 0.3 m/s), and slowly.
  ASSERT_TRUE(
      obs.wait_for([](const Snapshot& s) { return s.truth && s.truth->position()[2] < 0.02; }, Seconds(30)));
  EXPECT_LT(obs.watch().max_descent_mps, 0.3 + 0.2);
  EXPECT_TRUE(flight.stack().dead().empty());
  ASSERT_NO_FATAL_FAILURE(flight.stop());
  // The recording has the failsafe status.
  const auto status = flight.table("pf_controller_status.csv");
  bool recorded = false;
  for (std::size_t i = 0; i < status.rows(); ++i) recorded |= status.integer(i, status.column("mode")) == 2;
  EXPECT_TRUE(recorded);
  (void)at_failsafe;

  // `type: replay` serves this flight's poses again, in order, paced as recorded (here 20x).
  pf::mocap::ReplaySource replay(flight.dir() / "recording-1.mcap", 20.0);
  EXPECT_EQ(replay.announced_bodies(), std::vector<std::string>{"vehicle1"});
  ASSERT_TRUE(replay.open(nullptr));
  const auto poses = flight.table("pf_mocap_pose.csv");
  std::size_t served = 0;
  const auto start = Clock::now();
  while (auto f = replay.next(std::chrono::milliseconds(200))) {
    ASSERT_EQ(f->bodies.size(), 1u);
    if (served < poses.rows()) {
      EXPECT_EQ(f->bodies[0].position.x(), poses.number(served, poses.column("position_x"))) << served;
    }
    ++served;
  }
  EXPECT_EQ(served, poses.rows());
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  std::cout << "replay of " << served << " poses at 20x took " << took << " s\n";
  EXPECT_GT(took, 0.5);  // paced: the flight lasted over 15 s
}

TEST(ProtocolFlight, NatNetYUpHoverThenEmulatorSilenceEngagesTheFailsafe) {
  hover_then_silence({"natnet", "y-up"}, 207);
}
TEST(ProtocolFlight, VrpnHoverThenEmulatorSilenceEngagesTheFailsafe) {
  hover_then_silence({"vrpn", "z-up"}, 208);
}

// A square that starts once the vehicle hovers: hold (0, 0, 1) for 8 s, then a 1 m corner every 4 s.
constexpr const char* kSquareMission =
    "name: late-square\nduration_s: 26\nwaypoints:\n  - {t: 0, position: [0, 0, 1]}\n"
    "  - {t: 8, position: [1, 0, 1]}\n  - {t: 12, position: [1, 1, 1]}\n  - {t: 16, position: [0, 1, 1]}\n"
    "  - {t: 20, position: [0, 0, 1]}\n";

// IAE of |position error| [m s] from the first status with the first corner in force, over 16 s.
double square_iae(const CsvTable& status) {
  const auto c_stamp = status.column("stamp_ns"), c_x = status.column("reference_position_x"),
             c_ex = status.column("position_error_x"), c_ey = status.column("position_error_y"),
             c_ez = status.column("position_error_z");
  std::optional<uint64_t> start, previous;
  double iae = 0.0;
  for (std::size_t i = 0; i < status.rows(); ++i) {
    const uint64_t t = status.integer(i, c_stamp);
    if (!start && status.number(i, c_x) == 1.0) start = t;
    if (!start) continue;
    if (t > *start + 16'000'000'000ull) break;
    const double e = std::sqrt(std::pow(status.number(i, c_ex), 2) + std::pow(status.number(i, c_ey), 2) +
                               std::pow(status.number(i, c_ez), 2));
    if (previous && t > *previous) iae += e * static_cast<double>(t - *previous) * 1e-9;
    previous = t;
  }
  return start ? iae : NAN;
}

double fly_square(const std::string& name, int domain, std::optional<Protocol> p) {
  const auto mission_dir = fresh_dir("mocap-square-mission-" + name);
  write_file(mission_dir / "late_square.yaml", kSquareMission);
  ProtocolFlight flight("square-" + name, domain, p, (mission_dir / "late_square.yaml").string());
  flight.start_and_arm();
  if (::testing::Test::HasFatalFailure()) return NAN;
  auto& obs = flight.observer();
  // The first corner in force, then the last one (back at the start) held for 3.5 s.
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
  return square_iae(flight.table("pf_controller_status.csv"));
}

TEST(ProtocolFlight, SquareThroughEachProtocolMatchesTheSimBackend) {
  const double sim = fly_square("sim", 209, std::nullopt);
  const double natnet = fly_square("natnet", 210, Protocol{"natnet", "z-up"});
  const double vrpn = fly_square("vrpn", 211, Protocol{"vrpn", "y-up"});
  std::cout << "square IAE (|e|, 16 s from the first corner, 100 Hz): sim " << sim << " m s, natnet "
            << natnet << " m s (" << 100.0 * (natnet / sim - 1.0) << " %), vrpn " << vrpn << " m s ("
            << 100.0 * (vrpn / sim - 1.0) << " %)\n";
  ASSERT_TRUE(std::isfinite(sim) && std::isfinite(natnet) && std::isfinite(vrpn));
  EXPECT_NEAR(natnet / sim, 1.0, 0.10);
  EXPECT_NEAR(vrpn / sim, 1.0, 0.10);
}

TEST(ProtocolFlight, BadMocapConfigIsRefusedAtStart) {
  const auto dir = fresh_dir("mocap-bad-config");
  struct Case {
    std::string yaml, expect;
  };
  const std::vector<Case> cases = {
      {"type: optitrack\n", "optitrack"},
      {"type: natnet\nclock: realtime\nnatnet: {command_port: 99999}\n", "natnet.command_port"},
      {"type: vrpn\nclock: lockstep\n", "realtime only"},
  };
  for (const auto& c : cases) {
    write_file(dir / "m.yaml", c.yaml);
    const int rc = run_program({bin("pf-mocap"), "--config", (dir / "m.yaml").string(), "--domain", "212"},
                               dir / "out", dir / "err", Seconds(30));
    const std::string err = read_file(dir / "err");
    EXPECT_EQ(rc, 1) << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << err;
  }
}

TEST(ProtocolFlight, BodyMapNamingAnUnknownBodyIsWarnedWithTheNamesTheServerHas) {
  const auto dir = fresh_dir("mocap-unknown-body");
  Process emulator, mocap;
  const int port = 20213;
  ASSERT_TRUE(emulator.spawn({bin("pf-mocap-emulator"), "natnet", "--port", std::to_string(port), "--body",
                              "quad:1", "--body", "wand:9", "--domain", "213"},
                             dir / "emulator.log"));
  write_file(dir / "m.yaml",
             "type: natnet\nclock: realtime\nbodies: [{name: qaud, vehicle: 1}]\nnatnet: {command_port: " +
                 std::to_string(port) + "}\n");
  ASSERT_TRUE(mocap.spawn({bin("pf-mocap"), "--config", (dir / "m.yaml").string(), "--domain", "213"},
                          dir / "mocap.log"));
  std::string log;
  const auto end = Clock::now() + Seconds(30);
  while (Clock::now() < end && log.find("does not have") == std::string::npos) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    log = read_file(dir / "mocap.log");
  }
  EXPECT_NE(log.find("the body map names qaud which the server does not have (it has: quad, wand)"),
            std::string::npos)
      << log;
  mocap.signal(SIGTERM);
  emulator.signal(SIGTERM);
  EXPECT_TRUE(exited_zero(mocap.wait(Seconds(10))));
  EXPECT_TRUE(exited_zero(emulator.wait(Seconds(10))));
}

}  // namespace
}  // namespace pf::test

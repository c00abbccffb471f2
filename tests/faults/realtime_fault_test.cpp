// Fault injection in realtime, multi-process: one of pf-mocap, pf-controller, pf-setpoint and
// pf-logger is killed (SIGKILL) or stopped (SIGSTOP) mid-flight, at a time drawn from the test's
// name so a failure replays with the same delay. The test starts the five services itself, watches
// pf/sim/truth, pf/vehicle/status and pf/controller/status over DDS, and asserts the defined safe
// state, that nothing else died, that the process rejoins once restarted or continued, and that
// every recording is readable afterwards. Bounds are states and orders with generous waits (a
// loaded 2-core CI machine), never tight timings; tools/bench-faults measures the timings.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sstream>
#include <string_view>

#include "realtime_stack.hpp"
#include "test_files.hpp"

namespace pf::test {
namespace {

using namespace rt;
using namespace std::chrono_literals;

enum class Fault { Kill, Stop };

// Waits for states: long enough for a loaded 2-core machine, never a timing assertion.
constexpr Seconds kStateTimeout{30.0};
constexpr double kPlantDurationS = 240.0;  // far beyond a test's flight, inside ctest's 300 s timeout
constexpr double kArmWaitS = 30.0;
constexpr double kCommandTimeoutS = 0.05;  // services/plant/plant.yaml safety.command_timeout_s
// How late a loaded machine may deliver the cut to this observer: the plant's step, the truth
// sample and this process all wait for a core. Below 1 s on purpose: a Fast DDS write that blocks
// on the locked SHM port of the killed reader (1 s per attempt, seen here) must fail the test.
constexpr double kLoadedMarginS = 0.95;
constexpr double kDescentLimitMps = 0.5;
constexpr double kTiltLimitDeg = 30.0;
constexpr double kTrackingLimitM = 0.1;
// How long a set-point must have been in force before the distance from it counts.
constexpr Seconds kSetpointSettle{3.0};
constexpr Seconds kHold{3.0};          // a stopped or dead input: long enough for its safe state
constexpr Seconds kLoggerHold{2.0};    // the logger is nobody's input
constexpr Seconds kSetpointHold{3.5};  // past the controller's set-point timeout (2.5 s)
// The controller's watchdogs (shipped realtime defaults: pose 0.1 s, IMU 0.05 s) latch FAILSAFE.
// On a loaded machine a late sample alone trips them: seen here at load 5-8 on 2 cores, without any
// fault, "IMU lost: last sample 0.051 s old" (zero thrust: touchdown at 4.4 m/s from 1 m) and "pose
// lost: last fresh pose 0.101 s old", with inputs up to 0.2 s late. The tests give both 0.3 s: above
// what scheduling alone delays here, below the 1 s a publisher blocks on the SHM port of a killed
// reader, so that stall still fails the test. Shorter stalls a fault causes (~0.1 s while a
// stopped reader's port is health-checked) cannot be told from load here; tools/bench-faults
// measures them with the shipped values.
constexpr const char* kControllerConfig = "failsafe: {pose_timeout_s: 0.3, imu_timeout_s: 0.3}\n";

// FNV-1a: the same delay for the same test name on every machine and standard library build.
uint64_t name_seed(std::string_view text) {
  uint64_t h = 1469598103934665603ull;
  for (char c : text) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

std::string current_test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name();
}

// Seconds after the vehicle first reached 0.8 m at which the fault strikes, in [1, 3).
double fault_delay_s(const std::string& test_name) {
  std::mt19937_64 random(name_seed(test_name));
  // Not std::uniform_real_distribution, whose algorithm the standard leaves open.
  return 1.0 + 2.0 * static_cast<double>(random() >> 11) * 0x1.0p-53;
}

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : "; ") + s;
  return out;
}

std::string tail(const std::string& text, std::size_t lines) {
  std::size_t pos = text.size();
  for (std::size_t n = 0; n <= lines && pos > 0; ++n) pos = text.rfind('\n', pos - 1);
  return pos == std::string::npos ? text : text.substr(pos + 1);
}

std::string controller_config(const std::filesystem::path& dir) {
  const auto file = dir / "controller.yaml";
  write_file(file, kControllerConfig);
  return file.string();
}

struct Case {
  Service target;
  Fault fault;
  std::string mission;
  int domain;
};

StackOptions stack_options(const Case& c, const std::filesystem::path& dir) {
  StackOptions o;
  o.dir = dir;
  o.bin_dir = std::filesystem::path(bin(""));
  o.domain = c.domain;
  o.mission = c.mission;
  o.controller_config = controller_config(dir);
  o.plant_duration_s = kPlantDurationS;
  return o;
}

class FaultRun {
 public:
  explicit FaultRun(const Case& c)
      : case_(c),
        test_name_(current_test_name()),
        dir_(fresh_dir("rt-" + std::string(name(c.target)) + (c.fault == Fault::Kill ? "-kill-" : "-stop-") +
                       c.mission)),
        observer_(c.domain),
        stack_(stack_options(c, dir_)) {}

  void run() {
    ASSERT_NO_FATAL_FAILURE(take_off());
    ASSERT_NO_FATAL_FAILURE(fly_until_the_fault());
    ASSERT_NO_FATAL_FAILURE(inject());
    switch (case_.target) {
      case Service::Mocap:
        ASSERT_NO_FATAL_FAILURE(expect_failsafe_landing());
        break;
      case Service::Controller:
        ASSERT_NO_FATAL_FAILURE(expect_vehicle_cut());
        break;
      case Service::Setpoint:
        ASSERT_NO_FATAL_FAILURE(expect_last_setpoint_holds());
        break;
      case Service::Logger:
        ASSERT_NO_FATAL_FAILURE(expect_flight_unaffected(kLoggerHold));
        break;
      case Service::Plant:
      case Service::Joystick:
        FAIL() << "not a fault target here";
    }
    ASSERT_NO_FATAL_FAILURE(rejoin());
    ASSERT_NO_FATAL_FAILURE(stop_and_check_recordings());
  }

 private:
  // What the stack looked like, for failure messages: every process, the latest statuses and the
  // end of each log.
  std::string state() {
    std::ostringstream out;
    const Snapshot s = observer_.snapshot();
    out << "\n  run dir " << dir_.string() << ", fault delay " << delay_s_ << " s (from '" << test_name_
        << "')";
    const auto dead = stack_.dead();
    out << "\n  not running: " << (dead.empty() ? "none" : join(dead));
    if (s.truth) {
      out << "\n  truth: z " << s.truth->position()[2] << " m, v_z " << s.truth->velocity()[2]
          << " m/s, thrust " << s.truth->thrust() << " N";
    }
    if (s.vehicle) {
      out << "\n  vehicle: arming " << int(s.vehicle->arming()) << ", motors " << s.vehicle->motors_on()
          << ", fresh " << s.vehicle->command_fresh() << ": " << s.vehicle->reason().to_string();
    }
    if (s.controller) {
      out << "\n  controller: mode " << int(s.controller->mode()) << ", inputs fresh "
          << s.controller->inputs_fresh() << ": " << s.controller->mode_reason().to_string();
    }
    // Lines that name a stalled process: a Fast DDS write or receive blocked on the SHM port lock
    // of a killed process, or the plant falling behind its clock.
    std::string stalls;
    for (Service svc : kServices) {
      std::istringstream log(stack_.log_text(svc));
      for (std::string line; std::getline(log, line);) {
        if (line.find("Interprocess mutex timeout") != std::string::npos ||
            line.find(" late by ") != std::string::npos)
          stalls += "\n    " + line;
      }
    }
    if (!stalls.empty()) out << "\n  stalls:" << stalls;
    for (Service svc : kServices)
      out << "\n--- " << stack_.process(svc).log().string() << "\n" << tail(stack_.log_text(svc), 12);
    return out.str();
  }

  // Every service but `except` keeps running (a stopped process counts as running).
  std::function<bool()> alive(std::optional<Service> except = std::nullopt) {
    return [this, except] { return stack_.dead(except).empty(); };
  }
  void expect_alive(std::optional<Service> except, const char* when) {
    const auto dead = stack_.dead(except);
    EXPECT_TRUE(dead.empty()) << when << ": " << join(dead);
  }

  void arm(const char* when) {
    std::string out;
    const int rc = stack_.arm(kArmWaitS, &out);
    ASSERT_EQ(rc, 0) << "pf-vehicle-ctl arm --wait-ready " << kArmWaitS << " " << when << ":\n"
                     << out << state();
  }

  bool wait(const std::function<bool(const Snapshot&)>& done, std::optional<Service> except) {
    return observer_.wait_for(done, kStateTimeout, alive(except));
  }
  bool wait_fired(const std::shared_ptr<const Trigger>& t, std::optional<Service> except) {
    return observer_.wait_fired(t, kStateTimeout, alive(except));
  }

  static bool above(const Snapshot& s, double z) { return s.truth && s.truth->position()[2] > z; }
  static bool flying(const Snapshot& s) {
    return s.controller && s.controller->mode() == pf::msg::MODE_FLYING && s.vehicle &&
           s.vehicle->arming() == pf::msg::ARMING_ARMED;
  }

  void take_off() {
    std::string error;
    ASSERT_TRUE(stack_.start_all(&error)) << error;
    ASSERT_NO_FATAL_FAILURE(arm("at the start"));
    ASSERT_TRUE(wait([](const Snapshot& s) { return above(s, 0.8) && flying(s); }, std::nullopt))
        << "no take-off to 0.8 m" << state();
  }

  void fly_until_the_fault() {
    delay_s_ = fault_delay_s(test_name_);
    std::cout << "[ fault    ] " << name(case_.target)
              << (case_.fault == Fault::Kill ? " SIGKILL" : " SIGSTOP") << " " << delay_s_
              << " s after reaching 0.8 m (seeded from '" << test_name_ << "')" << std::endl;
    const Snapshot before = observer_.snapshot();
    observer_.wait_for([](const Snapshot&) { return false; }, Seconds(delay_s_), alive());
    expect_alive(std::nullopt, "before the fault");
    const Snapshot s = observer_.snapshot();
    ASSERT_TRUE(flying(s)) << "not flying when the fault strikes" << state();
    ASSERT_EQ(s.failsafe_statuses, before.failsafe_statuses) << "a failsafe before the fault" << state();
    ASSERT_TRUE(s.setpoint.has_value());
  }

  void inject() {
    Process& p = stack_.process(case_.target);
    failsafe_before_ = observer_.snapshot().failsafe_statuses;
    observer_.reset_watch(kSetpointSettle);
    // Registered before the signal, so that the first sample showing the cut is the one timed.
    cut_ = observer_.probe_truth([](const pf::msg::SimTruth& t) { return t.thrust() == 0.0; });
    stale_ = observer_.probe_vehicle(
        [](const pf::msg::VehicleStatus& v) { return !v.motors_on() && !v.command_fresh(); });
    disarmed_ = observer_.probe_vehicle([](const pf::msg::VehicleStatus& v) {
      return v.arming() == pf::msg::ARMING_DISARMED &&
             v.reason().to_string().find("a new ARM is needed") != std::string::npos;
    });
    fault_at_ = Clock::now();
    ASSERT_TRUE(p.signal(case_.fault == Fault::Kill ? SIGKILL : SIGSTOP)) << state();
    if (case_.fault == Fault::Kill) {
      const auto st = p.wait(Seconds(10.0));
      ASSERT_TRUE(st.has_value()) << name(case_.target) << " did not die of SIGKILL" << state();
      EXPECT_TRUE(WIFSIGNALED(*st) && WTERMSIG(*st) == SIGKILL) << describe_status(*st);
    }
  }

  // Keeps the input away (dead or stopped) until `hold` has passed since the fault.
  void hold_for(Seconds hold) {
    observer_.wait_for([&](const Snapshot&) { return since(fault_at_) >= hold.count(); }, hold + 1s,
                       alive(case_.target));
    expect_alive(case_.target, "while the fault lasts");
  }

  // Mocap gone: FAILSAFE "pose lost", a slow level descent, touchdown, then zero thrust.
  void expect_failsafe_landing() {
    ASSERT_TRUE(
        wait([](const Snapshot& s) { return s.controller && s.controller->mode() == pf::msg::MODE_FAILSAFE; },
             case_.target))
        << "no FAILSAFE after the pose stream stopped" << state();
    const Watch w0 = observer_.watch();
    EXPECT_NE(w0.first_failsafe_reason.find("pose lost"), std::string::npos) << w0.first_failsafe_reason;
    ASSERT_TRUE(
        wait([](const Snapshot& s) { return s.truth && s.truth->position()[2] == 0.0; }, case_.target))
        << "no touchdown in the failsafe descent" << state();
    ASSERT_TRUE(wait(
        [](const Snapshot& s) {
          return s.truth && s.truth->position()[2] == 0.0 && s.truth->thrust() == 0.0;
        },
        case_.target))
        << "motors not off after the touchdown" << state();
    const Watch w = observer_.watch();
    EXPECT_LT(w.max_descent_mps, kDescentLimitMps) << "fastest descent after the fault [m/s]";
    EXPECT_LT(w.max_tilt_deg, kTiltLimitDeg) << "largest tilt after the fault [deg]";
    // The plant's own account of the touchdown (the speed at contact, which the observer may miss).
    const std::string log = stack_.log_text(Service::Plant);
    const std::regex touchdown(R"(touchdown at t = [0-9.]+ s, ([0-9.]+) m/s)");
    double last_speed = -1.0;
    for (auto it = std::sregex_iterator(log.begin(), log.end(), touchdown); it != std::sregex_iterator();
         ++it)
      last_speed = std::stod((*it)[1]);
    EXPECT_GE(last_speed, 0.0) << "no touchdown in the plant log" << state();
    EXPECT_LT(last_speed, kDescentLimitMps) << "touchdown speed [m/s] in the plant log";
    hold_for(kHold);
  }

  // Controller gone: the vehicle cuts thrust within its command timeout (plus what a loaded machine
  // adds), reports the commands stale, and disarms later.
  void expect_vehicle_cut() {
    ASSERT_TRUE(wait_fired(cut_, case_.target)) << "thrust never cut after the commands stopped" << state();
    const Trigger cut = observer_.read(cut_);
    const double cut_s = std::chrono::duration<double>(*cut.fired_at - fault_at_).count();
    EXPECT_LE(cut_s, kCommandTimeoutS + kLoadedMarginS) << "thrust cut " << cut_s << " s after the signal";
    ASSERT_TRUE(wait_fired(stale_, case_.target))
        << "the vehicle status never said motors off, commands stale" << state();
    ASSERT_TRUE(wait_fired(disarmed_, case_.target))
        << "the vehicle never disarmed after the stale commands" << state();
    const Trigger stale = observer_.read(stale_), disarmed = observer_.read(disarmed_);
    EXPECT_NE(stale.what.find("stale"), std::string::npos) << "cut reason: " << stale.what;
    EXPECT_LE(*stale.fired_at, *disarmed.fired_at) << "disarmed before the motors were cut";
    hold_for(kHold);
  }

  // Set-points gone: the controller says so but keeps flying at the last one; no failsafe.
  void expect_last_setpoint_holds() {
    ASSERT_TRUE(wait(
        [](const Snapshot& s) {
          return s.controller &&
                 s.controller->mode_reason().to_string().find("set-point stale") != std::string::npos;
        },
        case_.target))
        << "the controller never reported the set-point stale" << state();
    const Snapshot s = observer_.snapshot();
    EXPECT_EQ(s.controller->mode(), pf::msg::MODE_FLYING) << state();
    hold_for(kSetpointHold);
    expect_tracking("while the set-point source was gone");
  }

  void expect_flight_unaffected(Seconds hold) {
    hold_for(hold);
    const Snapshot s = observer_.snapshot();
    EXPECT_TRUE(flying(s)) << state();
    expect_tracking("while the logger was gone");
  }

  void expect_tracking(const char* when) {
    const Watch w = observer_.watch();
    const Snapshot s = observer_.snapshot();
    EXPECT_EQ(s.failsafe_statuses, failsafe_before_)
        << "FAILSAFE " << when << ": " << w.first_failsafe_reason << state();
    EXPECT_FALSE(w.disarmed_seen) << "vehicle disarmed " << when << state();
    // On the square a corner may have changed just before the fault: samples count once the
    // set-point has been in force for kSetpointSettle, and the hold outlasts that.
    // The 95th percentile: a vehicle that cuts for a scheduling hiccup longer than its command
    // timeout sags a few centimetres for a moment without having been affected by the fault.
    if (!w.distances_m.empty()) {
      EXPECT_LT(percentile95(w.distances_m), kTrackingLimitM)
          << "95th percentile of the distance from the set-point " << when << " [m] (largest "
          << w.max_distance_m << " m, " << w.distances_m.size() << " samples)";
    }
  }

  void rejoin() {
    Process& p = stack_.process(case_.target);
    const auto rejoined_setpoint = observer_.probe_setpoint([](const pf::msg::Setpoint&) { return true; });
    std::string error;
    if (case_.fault == Fault::Kill) {
      ASSERT_TRUE(stack_.start(case_.target, &error)) << error;
    } else {
      continued_wall_ns_ = wall_ns();
      ASSERT_TRUE(p.signal(SIGCONT)) << state();
    }
    const pid_t pid = p.pid();
    switch (case_.target) {
      case Service::Mocap:
        // The vehicle is still armed (the controller kept sending zero thrust), so pf-vehicle-ctl
        // does not wait: the controller must hold fresh poses again before it accepts the ARM.
        ASSERT_TRUE(wait([](const Snapshot& s) { return s.controller && s.controller->inputs_fresh(); },
                         std::nullopt))
            << "the controller never had fresh inputs again after the mocap rejoined" << state();
        [[fallthrough]];
      case Service::Controller:
        ASSERT_NO_FATAL_FAILURE(arm("after the rejoin"));
        ASSERT_TRUE(wait([](const Snapshot& s) { return above(s, 0.8) && flying(s); }, std::nullopt))
            << "no flight again after the " << name(case_.target) << " rejoined and a new ARM" << state();
        break;
      case Service::Setpoint:
        ASSERT_TRUE(wait_fired(rejoined_setpoint, std::nullopt))
            << "no set-point from the rejoined publisher" << state();
        ASSERT_TRUE(wait(
            [](const Snapshot& s) { return flying(s) && s.controller->mode_reason().to_string().empty(); },
            std::nullopt))
            << "the controller did not take the rejoined set-points" << state();
        break;
      case Service::Logger:
        if (case_.fault == Fault::Kill) {
          ASSERT_TRUE(wait(
              [pid](const Snapshot& s) {
                const auto it = s.health.find("pf-logger");
                return it != s.health.end() && it->second.pid() == static_cast<uint32_t>(pid) &&
                       it->second.state() == pf::msg::HEALTH_READY;
              },
              std::nullopt))
              << "the restarted logger never said READY" << state();
        }
        break;
      case Service::Plant:
      case Service::Joystick:
        break;
    }
    if (case_.target == Service::Setpoint || case_.target == Service::Logger) {
      // The flight just goes on: at the set-point once it has been in force a while, no failsafe.
      const uint64_t samples = observer_.watch().distance_samples;
      ASSERT_TRUE(
          observer_.wait_for([&](const Snapshot& s) { return s.watch.distance_samples > samples + 250; },
                             kStateTimeout, alive()))
          << "no settled flight after the rejoin" << state();
      expect_tracking("around the rejoin");
    } else {
      // A moment of flight after the climb, so the recordings hold it.
      observer_.wait_for([](const Snapshot&) { return false; }, 1s, alive());
    }
    expect_alive(std::nullopt, "after the rejoin");
  }

  void stop_and_check_recordings() {
    const auto statuses = stack_.stop_all(Seconds(20.0));
    for (Service s : kServices) {
      const auto it = statuses.find(s);
      ASSERT_NE(it, statuses.end()) << name(s) << " did not stop" << state();
      EXPECT_TRUE(exited_zero(it->second)) << name(s) << ": " << describe_status(it->second) << "\n"
                                           << tail(stack_.log_text(s), 20);
    }
    const auto& files = stack_.recordings();
    ASSERT_EQ(files.size(), case_.target == Service::Logger && case_.fault == Fault::Kill ? 2u : 1u);
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::string json_text, err;
      const int rc = stack_.bag_info(files[i], &json_text, &err);
      ASSERT_EQ(rc, 0) << "pf-bag info --json " << files[i] << ": " << err;
      const auto info = nlohmann::json::parse(json_text, nullptr, false);
      ASSERT_TRUE(info.is_object()) << json_text;
      const bool last = i + 1 == files.size();
      // The killed logger's file is salvaged: readable is the point; it may hold no whole chunk.
      if (last) {
        EXPECT_GT(info.value("messages", uint64_t{0}), 0u) << files[i] << " holds no samples: " << json_text;
        EXPECT_FALSE(info.value("salvaged", true)) << files[i] << " was closed cleanly";
      }
      if (last && case_.target == Service::Logger && case_.fault == Fault::Stop) {
        // Log times are receive times: samples after SIGCONT show the logger recording again.
        EXPECT_GT(info.value("end_ns", uint64_t{0}), continued_wall_ns_ + 500'000'000ull)
            << "the continued logger recorded nothing after SIGCONT";
      }
    }
  }

  Case case_;
  std::string test_name_;
  std::filesystem::path dir_;
  Observer observer_;  // before the stack: hears the services' first samples
  RealtimeStack stack_;
  double delay_s_ = 0.0;
  Clock::time_point fault_at_;
  uint64_t failsafe_before_ = 0;
  uint64_t continued_wall_ns_ = 0;
  std::shared_ptr<const Trigger> cut_, stale_, disarmed_;
};

void fly(const Case& c) {
  FaultRun run(c);
  run.run();
}

}  // namespace

// Domains 190..201: one per test, so ctest may run them in parallel.
TEST(RealtimeFault, MocapKilledDuringHover) { fly({Service::Mocap, Fault::Kill, "hover", 190}); }
TEST(RealtimeFault, MocapStoppedDuringHover) { fly({Service::Mocap, Fault::Stop, "hover", 191}); }
TEST(RealtimeFault, ControllerKilledDuringHover) { fly({Service::Controller, Fault::Kill, "hover", 192}); }
TEST(RealtimeFault, ControllerStoppedDuringHover) { fly({Service::Controller, Fault::Stop, "hover", 193}); }
TEST(RealtimeFault, SetpointKilledDuringHover) { fly({Service::Setpoint, Fault::Kill, "hover", 194}); }
TEST(RealtimeFault, SetpointStoppedDuringHover) { fly({Service::Setpoint, Fault::Stop, "hover", 195}); }
TEST(RealtimeFault, LoggerKilledDuringHover) { fly({Service::Logger, Fault::Kill, "hover", 196}); }
TEST(RealtimeFault, LoggerStoppedDuringHover) { fly({Service::Logger, Fault::Stop, "hover", 197}); }
TEST(RealtimeFault, MocapKilledDuringSquare) { fly({Service::Mocap, Fault::Kill, "square", 198}); }
TEST(RealtimeFault, ControllerKilledDuringSquare) { fly({Service::Controller, Fault::Kill, "square", 199}); }
TEST(RealtimeFault, SetpointKilledDuringSquare) { fly({Service::Setpoint, Fault::Kill, "square", 200}); }
TEST(RealtimeFault, LoggerKilledDuringSquare) { fly({Service::Logger, Fault::Kill, "square", 201}); }

}  // namespace pf::test

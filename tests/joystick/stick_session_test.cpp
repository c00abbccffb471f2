// Stick sessions flown for real: pf-plant, pf-mocap, pf-controller and pf-logger in realtime (plus
// pf-setpoint when a mission shares command), pf-joystick reading a FIFO into which
// pf-joystick-emulate plays a fixture (tests/joystick/fixtures) as the kernel's js_event records.
// Every assertion is on the recording the logger wrote (CSV), with state and order checks and
// time windows generous enough for a loaded 2-core machine; tight timings are not asserted here.
// DDS domains 202..206.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "realtime_stack.hpp"
#include "test_files.hpp"
#include "tools/flight_report/csv_table.hpp"

namespace pf::test {
namespace {

using namespace rt;
using pf::report::CsvTable;

constexpr Seconds kReadyTimeout{60.0};
constexpr double kPlantDurationS = 120.0;  // a bound if this test is killed before it stops the stack
// As in the realtime fault tests: watchdogs that a loaded machine's scheduling alone cannot trip.
constexpr const char* kControllerConfig = "failsafe: {pose_timeout_s: 0.3, imu_timeout_s: 0.3}\n";
// tests/joystick/joystick_test.yaml: workspace [-1, 1] x [-1, 1] x [0, 2], margin 0.2.
constexpr double kBoxHalf = 1.0, kBoxTop = 2.0, kMargin = 0.2;
constexpr double kMaxSpeedXy = 1.0;        // pf-joystick's default limits.max_speed_xy
constexpr double kHandoverSpeed = 1.0;     // services/controller/controller.yaml handover.speed_mps
constexpr double kJoystickPeriodS = 0.02;  // pf-joystick's default rate_hz: 50
// Scheduling jitter of a loaded machine on top (a late joystick sample carries a longer step).
constexpr double kStepToleranceM = 0.01;

struct Session {
  std::string name;
  int domain;
  std::string fixture;          // tests/joystick/fixtures/NAME.yaml
  std::string joystick_config;  // tests/joystick/NAME.yaml
  bool with_mission = false;    // pf-setpoint --mission hover as well
};

// One flight: the stack, then (once the vehicle could be armed) the emulator with the fixture.
class StickFlight {
 public:
  explicit StickFlight(const Session& s)
      : session_(s), dir_(fresh_dir("stick-" + s.name)), fifo_(dir_ / "js0"), observer_(s.domain) {
    write_file(dir_ / "controller.yaml", kControllerConfig);
    StackOptions o;
    o.dir = dir_;
    o.bin_dir = std::filesystem::path(bin(""));
    o.domain = s.domain;
    o.controller_config = (dir_ / "controller.yaml").string();
    o.plant_duration_s = kPlantDurationS;
    o.services = {Service::Plant, Service::Controller, Service::Mocap, Service::Logger, Service::Joystick};
    if (s.with_mission) o.services.push_back(Service::Setpoint);
    o.joystick_args = {"--device", fifo_.string(), "--config", source("tests/joystick/" + s.joystick_config)};
    stack_ = std::make_unique<RealtimeStack>(o);
  }

  ~StickFlight() {
    if (stack_) stack_->stop_all(Seconds(10.0));
  }

  // Starts everything, waits until an ARM would be accepted, plays the fixture and stops the stack.
  void fly(const std::function<void()>& while_playing = {}) {
    std::string error;
    // The FIFO before pf-joystick opens it (the emulator would create it too, but later).
    ASSERT_EQ(::mkfifo(fifo_.c_str(), 0600), 0) << fifo_;
    ASSERT_TRUE(stack_->start_all(&error)) << error;
    const bool ready = observer_.wait_for([](const Snapshot& s) { return s.vehicle && s.vehicle->armable(); },
                                          kReadyTimeout, [&] { return stack_->dead().empty(); });
    ASSERT_TRUE(ready) << "the vehicle never became armable; dead: " << join(stack_->dead())
                       << "\njoystick log:\n"
                       << stack_->log_text(Service::Joystick);
    emulator_start_ns_ = wall_ns();
    ASSERT_TRUE(emulator_.spawn({bin("pf-joystick-emulate"), "--fifo", fifo_.string(), "--script",
                                 source("tests/joystick/fixtures/" + session_.fixture), "--hold", "1.5"},
                                dir_ / "emulator.log"));
    if (while_playing) while_playing();
    const auto status = emulator_.wait(Seconds(90.0));
    ASSERT_TRUE(status) << "the emulator did not finish the session";
    EXPECT_TRUE(exited_zero(status)) << describe_status(*status) << "\n" << read_file(emulator_.log());
    EXPECT_TRUE(stack_->dead().empty()) << "died during the session: " << join(stack_->dead());
    const auto stopped = stack_->stop_all(Seconds(20.0));
    for (const auto& [service, st] : stopped) {
      EXPECT_TRUE(exited_zero(st)) << name(service) << ": " << describe_status(st);
    }
    joystick_log_ = read_file(stack_->process(Service::Joystick).log());
  }

  CsvTable table(const std::string& topic_file) const {
    return CsvTable::load((dir_ / "logger-1" / topic_file).string());
  }
  // Wall-clock time of a fixture time [ns] (set-point and joystick stamps are CLOCK_REALTIME).
  uint64_t at(double fixture_s) const { return emulator_start_ns_ + static_cast<uint64_t>(fixture_s * 1e9); }
  const std::string& joystick_log() const { return joystick_log_; }
  const std::filesystem::path& dir() const { return dir_; }
  int domain() const { return session_.domain; }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string out;
    for (const auto& s : v) out += (out.empty() ? "" : "; ") + s;
    return out;
  }

  Session session_;
  std::filesystem::path dir_, fifo_;
  Observer observer_;
  std::unique_ptr<RealtimeStack> stack_;
  Process emulator_;
  uint64_t emulator_start_ns_ = 0;
  std::string joystick_log_;
};

struct Vec3 {
  double x, y, z;
};
Vec3 vec(const CsvTable& t, std::size_t row, const std::string& prefix) {
  return {t.number(row, t.column(prefix + "_x")), t.number(row, t.column(prefix + "_y")),
          t.number(row, t.column(prefix + "_z"))};
}
double distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

// The controller's statuses of one source: the set-point in force and the measured position
// (reference + position error), on the controller's clock.
struct Track {
  std::vector<double> t_s;
  std::vector<Vec3> reference, measured;
};
Track track_of(const CsvTable& status, const std::string& source) {
  Track tr;
  const auto c_src = status.column("setpoint_source"), c_stamp = status.column("stamp_ns"),
             c_mode = status.column("mode");
  for (std::size_t i = 0; i < status.rows(); ++i) {
    if (status.text(i, c_src) != source || status.integer(i, c_mode) != 1) continue;  // MODE_FLYING
    const Vec3 r = vec(status, i, "reference_position"), e = vec(status, i, "position_error");
    tr.t_s.push_back(static_cast<double>(status.integer(i, c_stamp)) * 1e-9);
    tr.reference.push_back(r);
    tr.measured.push_back({r.x + e.x, r.y + e.y, r.z + e.z});
  }
  return tr;
}

// RMS distance of the measured position from the reference `lag_s` earlier (linear interpolation).
double rms_at_lag(const Track& tr, double lag_s) {
  double sum = 0.0;
  std::size_t n = 0, j = 0;
  for (std::size_t i = 0; i < tr.t_s.size(); ++i) {
    const double t = tr.t_s[i] - lag_s;
    while (j + 1 < tr.t_s.size() && tr.t_s[j + 1] <= t) ++j;
    if (t < tr.t_s.front() || j + 1 >= tr.t_s.size()) continue;
    const double a = (t - tr.t_s[j]) / (tr.t_s[j + 1] - tr.t_s[j]);
    const Vec3& p = tr.reference[j];
    const Vec3& q = tr.reference[j + 1];
    const Vec3 r{p.x + a * (q.x - p.x), p.y + a * (q.y - p.y), p.z + a * (q.z - p.z)};
    const double d = distance(tr.measured[i], r);
    sum += d * d;
    ++n;
  }
  return n == 0 ? INFINITY : std::sqrt(sum / static_cast<double>(n));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

TEST(StickSession, BoxPatternFollowsTheSticksInsideTheWorkspace) {
  StickFlight flight({"box", 202, "box.yaml", "joystick_test.yaml"});
  ASSERT_NO_FATAL_FAILURE(flight.fly());

  // Never outside the workspace box; the pattern reached each wall; take-off and landing heights.
  const auto truth = flight.table("pf_sim_truth.csv");
  ASSERT_GT(truth.rows(), 1000u);
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0, max_z = 0, min_z = 0;
  for (std::size_t i = 0; i < truth.rows(); ++i) {
    const Vec3 p = vec(truth, i, "position");
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
    min_z = std::min(min_z, p.z), max_z = std::max(max_z, p.z);
  }
  std::cout << "box flight: x in [" << min_x << ", " << max_x << "], y in [" << min_y << ", " << max_y
            << "], z in [" << min_z << ", " << max_z << "] m\n";
  EXPECT_GE(min_x, -kBoxHalf);
  EXPECT_LE(max_x, kBoxHalf);
  EXPECT_GE(min_y, -kBoxHalf);
  EXPECT_LE(max_y, kBoxHalf);
  EXPECT_LE(max_z, kBoxTop);
  EXPECT_GE(min_z, 0.0);
  // Each leg ran into its wall (set-points stop at 0.8 m): the vehicle got near every side.
  EXPECT_GT(max_x, kBoxHalf - kMargin - 0.15);
  EXPECT_LT(min_x, -(kBoxHalf - kMargin - 0.15));
  EXPECT_GT(max_y, kBoxHalf - kMargin - 0.15);
  EXPECT_LT(min_y, -(kBoxHalf - kMargin - 0.15));
  EXPECT_NEAR(max_z, 1.0, 0.15) << "take-off height";
  EXPECT_LT(vec(truth, truth.rows() - 1, "position").z, 0.05) << "not landed at the end";

  // The joystick's set-points: inside the box shrunk by the margin, and they moved.
  const auto setpoints = flight.table("pf_setpoint.csv");
  const auto c_src = setpoints.column("source"), c_rel = setpoints.column("released");
  std::size_t joystick_rows = 0;
  for (std::size_t i = 0; i < setpoints.rows(); ++i) {
    if (setpoints.text(i, c_src) != "joystick" || setpoints.integer(i, c_rel) != 0) continue;
    ++joystick_rows;
    const Vec3 p = vec(setpoints, i, "position");
    EXPECT_LE(std::max(std::abs(p.x), std::abs(p.y)), kBoxHalf - kMargin + 1e-9) << "row " << i;
    EXPECT_LE(p.z, kBoxTop - kMargin + 1e-9) << "row " << i;
    EXPECT_GE(p.z, -1e-9) << "row " << i;
  }
  EXPECT_GT(joystick_rows, 500u) << "50 Hz over a 17 s session";

  // Tracking, from the controller's own statuses: error now, and the lag that explains it best.
  const auto status = flight.table("pf_controller_status.csv");
  const Track tr = track_of(status, "joystick");
  ASSERT_GT(tr.t_s.size(), 500u);
  double best_lag = 0.0, best_rms = rms_at_lag(tr, 0.0);
  const double rms_now = best_rms;
  for (double lag = 0.01; lag <= 1.0; lag += 0.01) {
    const double r = rms_at_lag(tr, lag);
    if (r < best_rms) best_rms = r, best_lag = lag;
  }
  double max_error = 0.0;
  for (std::size_t i = 0; i < tr.t_s.size(); ++i)
    max_error = std::max(max_error, distance(tr.measured[i], tr.reference[i]));
  std::cout << "box flight tracking: RMS error " << rms_now << " m (max " << max_error << " m); lag "
            << best_lag << " s, RMS error at that lag " << best_rms << " m\n";
  EXPECT_LT(rms_now, 0.15);
  EXPECT_LT(max_error, 0.35);
  EXPECT_LT(best_lag, 0.5);

  // Armed by the ARM button, disarmed by DISARM at the end.
  const auto vehicle = flight.table("pf_vehicle_status.csv");
  bool armed_by_joystick = false;
  for (std::size_t i = 0; i < vehicle.rows(); ++i) {
    armed_by_joystick |= vehicle.integer(i, vehicle.column("arming")) == 1 &&
                         vehicle.text(i, vehicle.column("last_control_sender")) == "pf-joystick";
  }
  EXPECT_TRUE(armed_by_joystick);
  EXPECT_EQ(vehicle.integer(vehicle.rows() - 1, vehicle.column("arming")), 0u) << "not disarmed at the end";
  EXPECT_EQ(count(flight.joystick_log(), "take-off to z"), 1u) << flight.joystick_log();
  EXPECT_EQ(count(flight.joystick_log(), "landing at z"), 1u) << flight.joystick_log();
}

TEST(StickSession, KillButtonCutsThrustAtTheNextStepAndLatches) {
  StickFlight flight({"kill", 203, "kill.yaml", "joystick_test.yaml"});
  ASSERT_NO_FATAL_FAILURE(flight.fly());

  // The arming states in order: ARMED, KILLED (the ARM at 6 s refused), DISARMED, ARMED, DISARMED.
  const auto vehicle = flight.table("pf_vehicle_status.csv");
  const auto c_arming = vehicle.column("arming"), c_stamp = vehicle.column("stamp_ns"),
             c_sender = vehicle.column("last_control_sender");
  std::vector<uint64_t> states;
  std::optional<uint64_t> killed_ns, rearmed_ns;
  for (std::size_t i = 0; i < vehicle.rows(); ++i) {
    const uint64_t a = vehicle.integer(i, c_arming);
    if (states.empty() || states.back() != a) states.push_back(a);
    if (!killed_ns && a == 2) {
      killed_ns = vehicle.integer(i, c_stamp);
      EXPECT_EQ(vehicle.text(i, c_sender), "pf-joystick");
    }
    if (killed_ns && !rearmed_ns && a == 1) rearmed_ns = vehicle.integer(i, c_stamp);
  }
  EXPECT_EQ(states, (std::vector<uint64_t>{0, 1, 2, 0, 1, 0}));
  ASSERT_TRUE(killed_ns && rearmed_ns);

  // No thrust from the first step after the KILLED status until the new ARM; flying before it.
  const auto truth = flight.table("pf_sim_truth.csv");
  const auto t_stamp = truth.column("stamp_ns"), t_thrust = truth.column("thrust");
  std::size_t after = 0, thrusting = 0;
  double z_at_kill = 0.0;
  for (std::size_t i = 0; i < truth.rows(); ++i) {
    const uint64_t stamp = truth.integer(i, t_stamp);
    if (stamp <= *killed_ns) z_at_kill = vec(truth, i, "position").z;
    if (stamp > *killed_ns && stamp < *rearmed_ns) {
      ++after;
      thrusting += truth.number(i, t_thrust) != 0.0;
    }
  }
  EXPECT_GT(z_at_kill, 0.8) << "not flying when the KILL took effect";
  EXPECT_GT(after, 100u);
  EXPECT_EQ(thrusting, 0u) << "truth samples with thrust after the KILLED status";
  EXPECT_EQ(count(flight.joystick_log(), "KILL sent"), 1u) << flight.joystick_log();
  EXPECT_EQ(count(flight.joystick_log(), " ARM sent"), 3u) << flight.joystick_log();
}

TEST(StickSession, JoystickTakesOverFromTheMissionAndGivesItBackWithoutAJump) {
  StickFlight flight({"handover", 204, "handover.yaml", "joystick_handover.yaml", true});
  ASSERT_NO_FATAL_FAILURE(flight.fly());

  const auto status = flight.table("pf_controller_status.csv");
  const auto c_src = status.column("setpoint_source"), c_stamp = status.column("stamp_ns");
  std::vector<std::string> owners;
  double max_excess = -INFINITY, max_step = 0.0;
  std::optional<Vec3> previous;
  uint64_t previous_stamp = 0;
  double farthest_from_mission = 0.0;
  const Vec3 mission{0.0, 0.0, 1.0};  // common/mission/missions/hover.yaml
  for (std::size_t i = 0; i < status.rows(); ++i) {
    const std::string src = status.text(i, c_src);
    if (src.empty()) continue;
    if (owners.empty() || owners.back() != src) owners.push_back(src);
    const Vec3 r = vec(status, i, "reference_position");
    const uint64_t stamp = status.integer(i, c_stamp);
    if (previous && stamp > previous_stamp) {
      const double dt = static_cast<double>(stamp - previous_stamp) * 1e-9;
      const double step = distance(r, *previous);
      // One step's motion at most: the joystick's own speed, plus the slew's on top in a hand-over,
      // over this status interval or one joystick period (its set-points come at 50 Hz, the
      // statuses at 100 Hz, so one status interval may carry a whole joystick step).
      max_excess =
          std::max(max_excess, step - (kMaxSpeedXy + kHandoverSpeed) * std::max(dt, kJoystickPeriodS));
      max_step = std::max(max_step, step);
    }
    if (src == "joystick") farthest_from_mission = std::max(farthest_from_mission, distance(r, mission));
    previous = r;
    previous_stamp = stamp;
  }
  std::cout << "hand-over: owners";
  for (const auto& o : owners) std::cout << " " << o;
  std::cout << "; largest set-point step " << max_step << " m; joystick flew " << farthest_from_mission
            << " m from the mission's set-point\n";
  EXPECT_EQ(owners, (std::vector<std::string>{"mission", "joystick", "mission", "joystick"}));
  EXPECT_LE(max_excess, kStepToleranceM) << "a set-point step larger than one step's motion";
  // Without the slew, giving command back would have jumped this far in one step.
  EXPECT_GT(farthest_from_mission, 0.4);
  EXPECT_EQ(count(flight.joystick_log(), "joystick takes command (stick moved)"), 1u)
      << flight.joystick_log();
  EXPECT_EQ(count(flight.joystick_log(), "command given back to the mission"), 1u) << flight.joystick_log();
}

TEST(StickSession, DeviceLossHoldsThenSticksWaitForCentreAndEchoShowsEvents) {
  StickFlight flight({"loss", 205, "device_loss.yaml", "joystick_test.yaml"});
  int echo_rc = -1;
  const auto echo_out = flight.dir() / "echo.out";
  ASSERT_NO_FATAL_FAILURE(flight.fly([&] {
    echo_rc = run_program({bin("pf-topic"), "echo", "pf/joystick/raw", "--count", "5", "--domain",
                           std::to_string(flight.domain())},
                          echo_out, flight.dir() / "echo.err", Seconds(60.0));
  }));
  // pf-topic echo saw the events live.
  EXPECT_EQ(echo_rc, 0) << read_file(flight.dir() / "echo.err");
  const std::string echoed = read_file(echo_out);
  EXPECT_NE(echoed.find("axes"), std::string::npos) << echoed;
  EXPECT_NE(echoed.find("connected"), std::string::npos) << echoed;

  // The loss is recorded: raw state with connected = false between connected ones, and on health.
  const auto raw = flight.table("pf_joystick_raw.csv");
  const auto r_conn = raw.column("connected"), r_stamp = raw.column("stamp_ns");
  std::vector<uint64_t> connected;
  std::optional<uint64_t> lost_ns;
  for (std::size_t i = 0; i < raw.rows(); ++i) {
    const uint64_t c = raw.integer(i, r_conn);
    if (connected.empty() || connected.back() != c) connected.push_back(c);
    if (!lost_ns && c == 0) lost_ns = raw.integer(i, r_stamp);
  }
  // Connected, unplugged, back; the last 0 is the emulator closing the FIFO when the session ends.
  EXPECT_EQ(connected, (std::vector<uint64_t>{1, 0, 1, 0}));
  ASSERT_TRUE(lost_ns);
  const auto health = flight.table("pf_health.csv");
  bool degraded = false;
  for (std::size_t i = 0; i < health.rows(); ++i) {
    degraded |= health.text(i, health.column("node")) == "pf-joystick" &&
                health.integer(i, health.column("state")) == 2 &&
                health.text(i, health.column("detail")).find("lost") != std::string::npos;
  }
  EXPECT_TRUE(degraded) << "no DEGRADED health with the loss";
  EXPECT_EQ(count(flight.joystick_log(), "gamepad lost"), 2u) << flight.joystick_log();  // once per loss
  EXPECT_EQ(count(flight.joystick_log(), "sticks centred"), 2u) << flight.joystick_log();

  // The set-point: brakes and holds after the loss, does not move while the replugged stick is off
  // centre (until fixture 8.0 s), moves again once centred and pushed back (8.5 to 9.5 s).
  const auto setpoints = flight.table("pf_setpoint.csv");
  const auto s_src = setpoints.column("source"), s_stamp = setpoints.column("stamp_ns");
  std::optional<double> x_at_loss, x_hold;
  double hold_min = INFINITY, hold_max = -INFINITY, x_end_of_back = INFINITY;
  std::size_t held = 0;
  for (std::size_t i = 0; i < setpoints.rows(); ++i) {
    if (setpoints.text(i, s_src) != "joystick") continue;
    const uint64_t stamp = setpoints.integer(i, s_stamp);
    const double x = setpoints.number(i, setpoints.column("position_x"));
    if (stamp <= *lost_ns) x_at_loss = x;
    // From 1 s after the loss (braking takes 0.5 s) to just before the stick is centred.
    if (stamp > *lost_ns + 1'000'000'000 && stamp < flight.at(7.8)) {
      hold_min = std::min(hold_min, x), hold_max = std::max(hold_max, x);
      if (!x_hold) x_hold = x;
      ++held;
    }
    if (stamp > flight.at(9.6) && stamp < flight.at(10.0)) x_end_of_back = std::min(x_end_of_back, x);
  }
  ASSERT_TRUE(x_at_loss && x_hold);
  std::cout << "device loss: set-point x " << *x_at_loss << " m at the loss, held at " << *x_hold
            << " m over " << held << " set-points, " << x_end_of_back << " m after flying back\n";
  EXPECT_GT(held, 50u);
  EXPECT_EQ(hold_min, hold_max) << "the set-point moved while the pad was gone or off centre";
  EXPECT_LT(*x_hold - *x_at_loss, 0.35) << "braked too late";
  EXPECT_LT(x_end_of_back, *x_hold - 0.3) << "sticks not enabled again after centring";
}

TEST(StickSession, BadConfigOrMappingIsRefusedAtStartWithFileAndKey) {
  const auto dir = fresh_dir("stick-bad-config");
  write_file(dir / "bad.yaml",
             "mapping: dualshock3\nworkspace: {min: [0, 0, 0], max: [1, 1, 1], margn: 0.2}\n");
  write_file(dir / "map.yaml", "axes: {forward: {index: 4}, throttle: {index: 1}}\n");
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"--config", (dir / "bad.yaml").string()}, "margn"},
      {{"--mapping", (dir / "map.yaml").string()}, "throttle"},
      {{"--mapping", "no-such-pad"}, "no-such-pad"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv = {bin("pf-joystick"), "--domain", "206"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const int rc = run_program(argv, dir / "out.txt", dir / "err.txt", Seconds(30.0));
    const std::string err = read_file(dir / "err.txt");
    EXPECT_EQ(rc, 1) << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << err;
    EXPECT_NE(err.find("pf-joystick: error:"), std::string::npos) << err;
  }
}

}  // namespace
}  // namespace pf::test

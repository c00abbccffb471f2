// Bad input is refused with the file, the key and the reason, or — at run time — dropped, counted
// and logged while the vehicle keeps its last valid set-point.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>

#include "dds/app.hpp"
#include "stack_harness.hpp"

using namespace pf::test;

namespace {

std::string refusal_of(const std::string& mission_yaml, const std::string& name) {
  const auto dir = fresh_dir("bad-mission-" + name);
  write_file(dir / "mission.yaml", mission_yaml);
  const auto r =
      run(quote(bin("pf-setpoint")) + " --domain 131 --mission " + quote((dir / "mission.yaml").string()),
          (dir / "err").string());
  EXPECT_NE(r.exit_code, 0);
  return read_file(dir / "err");
}

}  // namespace

TEST(BadInput, MissionWithNanUnknownKeyOrOutOfRangeIsRefusedAtStart) {
  const std::string nan =
      refusal_of("waypoints:\n  - {t: 0, position: [0, 0, 1]}\n  - {t: 5, position: [.nan, 0, 1]}\n", "nan");
  EXPECT_NE(nan.find("mission.yaml: waypoints[1].position[0]: expected a finite number"), std::string::npos)
      << nan;
  const std::string unknown = refusal_of("waypoints:\n  - {t: 0, position: [0, 0, 1], hold: 3}\n", "unknown");
  EXPECT_NE(unknown.find("waypoints[0].hold: unknown key"), std::string::npos) << unknown;
  const std::string range =
      refusal_of("waypoints:\n  - {t: 0, position: [0, 0, 1], yaw_deg: 720}\n", "range");
  EXPECT_NE(range.find("waypoints[0].yaw_deg: value 720 is out of range"), std::string::npos) << range;
  // One line, not a dump.
  EXPECT_EQ(std::count(range.begin(), range.end(), '\n'), 1) << range;
}

TEST(BadInput, NanSetpointAtRunTimeIsDroppedCountedAndTheLastValidOneKept) {
  const auto dir = fresh_dir("nan-setpoint");
  const std::string log = (dir / "controller.log").string();
  // The controller under test is a real pf-controller process, started and stopped by PID here.
  pid_t pid = 0;
  const std::string exe = bin("pf-controller");
  std::vector<std::string> args = {exe, "--clock", "realtime", "--profile", "lab", "--domain", "130"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  // Whatever assertion returns early, the child we started is stopped (by its PID).
  struct StopChild {
    pid_t pid;
    ~StopChild() {
      if (pid <= 0) return;
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  } guard{pid};

  {
    pf::dds::Participant p(130, "bad-input-test");
    std::mutex m;
    std::condition_variable cv;
    std::vector<pf::msg::ControllerStatus> statuses;
    // The controller runs in realtime: its endpoints take the realtime QoS, and so must ours.
    constexpr auto kQos = pf::dds::QosSet::Realtime;
    auto status_reader = p.make_reader<pf::msg::ControllerStatusPubSubType>(
        pf::dds::kControllerStatus,
        [&](const auto& s) {
          std::lock_guard lock(m);
          statuses.push_back(s);
          cv.notify_all();
        },
        kQos);
    auto setpoints = p.make_writer<pf::msg::SetpointPubSubType>(pf::dds::kSetpoint, kQos);
    auto poses = p.make_writer<pf::msg::MocapPosePubSubType>(pf::dds::kMocapPose, kQos);
    ASSERT_TRUE(setpoints.wait_for_matched(1, std::chrono::seconds(30)));
    ASSERT_TRUE(poses.wait_for_matched(1, std::chrono::seconds(30)));
    ASSERT_TRUE(status_reader.wait_for_matched(1, std::chrono::seconds(30)));

    auto send_setpoint = [&](double x, uint64_t seq) {
      pf::msg::Setpoint s;
      s.vehicle_id(1);
      s.seq(seq);
      s.position({x, 0.0, 1.0});
      setpoints.write(s);
    };
    // Set-points and poses travel on different topics and may arrive in either order, and a pose
    // before the first set-point produces no status: poll with a bounded wait per pose.
    auto status_after_pose = [&](uint64_t stamp) -> std::optional<pf::msg::ControllerStatus> {
      pf::msg::MocapPose pose;
      pose.vehicle_id(1);
      pose.stamp_ns(stamp);
      pose.tracking_valid(true);
      pose.orientation({1, 0, 0, 0});
      std::unique_lock lock(m);
      const auto before = statuses.size();
      lock.unlock();
      poses.write(pose);
      lock.lock();
      if (!cv.wait_for(lock, std::chrono::seconds(1), [&] { return statuses.size() > before; }))
        return std::nullopt;
      return statuses.back();
    };
    auto poll_until = [&](uint64_t first_stamp,
                          const std::function<bool(const pf::msg::ControllerStatus&)>& done) {
      std::optional<pf::msg::ControllerStatus> last;
      for (uint64_t i = 0; i < 120; ++i) {
        if (auto st = status_after_pose(first_stamp + i)) {
          last = st;
          if (done(*st)) break;
        }
      }
      return last;
    };
    send_setpoint(0.5, 0);
    auto st = poll_until(1000, [](const auto& s) { return s.position_error()[0] == -0.5; });
    ASSERT_TRUE(st.has_value()) << "the controller never reported a status";
    ASSERT_EQ(st->position_error()[0], -0.5);
    send_setpoint(std::nan(""), 1);
    send_setpoint(std::numeric_limits<double>::infinity(), 2);
    st = poll_until(2000, [](const auto& s) { return s.setpoints_rejected() >= 2; });
    ASSERT_TRUE(st.has_value());
    EXPECT_EQ(st->setpoints_rejected(), 2u);
    EXPECT_EQ(st->position_error()[0], -0.5) << "the last valid set-point (x = 0.5) must stay in force";
    EXPECT_TRUE(std::isfinite(st->thrust()));
  }
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  guard.pid = 0;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "pf-controller did not shut down cleanly";
  const std::string text = read_file(log);
  EXPECT_NE(text.find("dropped invalid set-point seq 1"), std::string::npos) << text;
  EXPECT_NE(text.find("dropped invalid set-point seq 2"), std::string::npos) << text;
}

TEST(BadInput, ALockstepSensorListThatCannotWorkIsRefusedAtStart) {
  const auto dir = fresh_dir("bad-sensors");
  const auto refusal = [&](const std::string& args, const std::string& label) {
    const auto r = run(quote(bin("pf-plant")) + " --domain 131 --clock lockstep " + args,
                       (dir / (label + ".err")).string());
    EXPECT_NE(r.exit_code, 0) << label;
    return read_file(dir / (label + ".err"));
  };
  // Two sensors acking under one name would be counted as one: the run could not be exact.
  std::string e = refusal("--sensors mocap,setpoint,mocap", "twice");
  EXPECT_NE(e.find("--sensors: sensor 'mocap' is listed twice"), std::string::npos) << e;
  e = refusal("--sensors a,b,c,d,e,f,g,h,i", "nine");
  EXPECT_NE(e.find("--sensors: at most 8 sensors, not 9"), std::string::npos) << e;
  e = run(quote(bin("pf-mocap")) + " --domain 131 --lockstep-node " + quote(std::string(65, 'm')),
          (dir / "mocap.err").string())
                  .exit_code == 0
          ? "(accepted)"
          : read_file(dir / "mocap.err");
  EXPECT_NE(e.find("--lockstep-node: a lockstep node name has 1 to 64 characters"), std::string::npos) << e;
}

TEST(BadInput, ARealtimePlantHeldForAPeerThatNeverComesSaysWhoAndDoesNotFly) {
  // realtime.wait_for from the config file, not only --wait-for: a launch file can hold the
  // vehicle's first step for its recorder.
  const auto dir = fresh_dir("realtime-wait-for");
  write_file(dir / "plant.yaml", "realtime: {wait_for: [pf-ghost]}\nlockstep: {start_timeout_s: 1}\n");
  const auto r = run(quote(bin("pf-plant")) + " --domain 145 --clock realtime --duration 5 --config " +
                         quote((dir / "plant.yaml").string()),
                     (dir / "err").string());
  EXPECT_NE(r.exit_code, 0);
  const std::string e = read_file(dir / "err");
  EXPECT_NE(e.find("realtime: peers not ready after 1 s: pf-ghost"), std::string::npos) << e;
  EXPECT_EQ(e.find("realtime: stepping at"), std::string::npos) << e;

  write_file(dir / "typo.yaml", "realtime: {wait_fro: [pf-logger]}\n");
  const auto t = run(quote(bin("pf-plant")) + " --domain 145 --clock realtime --config " +
                         quote((dir / "typo.yaml").string()),
                     (dir / "typo.err").string());
  EXPECT_NE(t.exit_code, 0);
  const std::string typo = read_file(dir / "typo.err");
  EXPECT_NE(typo.find("realtime.wait_fro: unknown key"), std::string::npos) << typo;
}

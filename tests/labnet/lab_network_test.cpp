// Three hosts in network namespaces that this test creates itself (tools/labnet): the mocap PC,
// the ground station (discovery server, recorder, controller, set-points) and the vehicle, on the
// lab network (services/launch/lab_hover.yaml: discovery through pf-discovery). The same split
// flies once on loopback first, so the two hovers and squares are compared in one run; meanwhile a packet
// capture on every real interface of the machine must see no RTPS datagram at all.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <thread>

#include "csv_table.hpp"
#include "lab_harness.hpp"
#include "launcher_arm_rows.hpp"
#include "passiflightPubSubTypes.h"
#include "realtime_stack.hpp"
#include "test_files.hpp"

namespace pf::test {
namespace {

using namespace rt;
constexpr int kLoopbackDomain = 226;
constexpr int kLabDomain = 227;
constexpr int kRestartDomain = 228;
constexpr int kSecureDomain = 223;
constexpr const char* kFlightSeconds = "16";
constexpr double kWindowS = 12.0;      // compared from lift-off on
constexpr double kSettledFromS = 6.0;  // the hover after the climb
constexpr double kHoverLimitM = 0.1;

// Counts frames carrying an RTPS message (UDP payload starting "RTPS") on one interface of the
// root namespace, seen in either direction, until stopped.
class RtpsCapture {
 public:
  explicit RtpsCapture(const std::string& interface) : interface_(interface) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    sockaddr_ll at{};
    at.sll_family = AF_PACKET;
    at.sll_protocol = htons(ETH_P_ALL);
    at.sll_ifindex = static_cast<int>(if_nametoindex(interface.c_str()));
    ok_ = fd_ >= 0 && at.sll_ifindex > 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&at), sizeof(at)) == 0;
    if (ok_) thread_ = std::thread([this] { run(); });
  }
  ~RtpsCapture() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }
  uint64_t rtps() const { return rtps_; }
  uint64_t frames() const { return frames_; }
  const std::string& interface() const { return interface_; }

 private:
  void run() {
    std::vector<uint8_t> buf(65536);
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
      if (n <= 0) continue;
      ++frames_;
      // Ethernet (loopback frames carry a zeroed one too), IPv4, UDP, then the payload.
      const std::size_t eth = 14;
      if (static_cast<std::size_t>(n) < eth + 20 || buf[12] != 0x08 || buf[13] != 0x00) continue;
      const auto* ip = reinterpret_cast<const iphdr*>(buf.data() + eth);
      if (ip->protocol != IPPROTO_UDP) continue;
      const std::size_t payload = eth + ip->ihl * 4u + 8u;
      if (static_cast<std::size_t>(n) >= payload + 4 && std::memcmp(buf.data() + payload, "RTPS", 4) == 0)
        ++rtps_;
    }
  }
  std::string interface_;
  int fd_ = -1;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> rtps_{0}, frames_{0};
  std::thread thread_;
};

std::vector<std::string> real_interfaces() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator("/sys/class/net")) {
    const auto name = entry.path().filename().string();
    if (name != "lo") out.push_back(name);
  }
  return out;
}

struct Hover {
  double iae = 0.0;          // integral of |p - p_ref| over kWindowS from lift-off [m s]
  double settled_p95_m = 0;  // 95th percentile distance from the set-point once settled
  double lift_off_s = -1.0;  // vehicle time of lift-off (-1: none)
  std::size_t samples = 0;
};

// From the ground station's CSV recording: the hover set-point is (0, 0, 1) until the first corner.
Hover analyse(const std::filesystem::path& logger_dir) {
  const auto t = pf::report::CsvTable::load((logger_dir / "pf_sim_truth.csv").string());
  const auto stamp = t.column("stamp_ns"), x = t.column("position_x"), y = t.column("position_y"),
             z = t.column("position_z");
  Hover h;
  std::optional<double> lift;
  double prev = 0.0;
  std::vector<double> settled;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double s = static_cast<double>(t.integer(i, stamp)) * 1e-9;
    const double dx = t.number(i, x), dy = t.number(i, y), dz = t.number(i, z) - 1.0;
    if (!lift && t.number(i, z) > 0.0) lift = prev = s;
    if (!lift || s - *lift > kWindowS) continue;
    h.iae += (std::abs(dx) + std::abs(dy) + std::abs(dz)) * (s - prev);
    prev = s;
    ++h.samples;
    if (s - *lift >= kSettledFromS) settled.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  h.settled_p95_m = percentile95(std::move(settled));
  h.lift_off_s = lift.value_or(-1.0);
  return h;
}

// The hold, then the paper's square: its first corner 20 s after the set-point publisher started,
// so the hover (12 s from lift-off) is over before it on a loaded machine too.
constexpr double kSquareS = 20.0;  // four corners, 5 s each
constexpr const char* kSquareFlightSeconds = "44";
const char* const kHoldThenSquare = R"(name: hold-then-square
duration_s: 40
waypoints:
  - {t: 0,  position: [0, 0, 1]}
  - {t: 20, position: [1, 0, 1]}
  - {t: 25, position: [1, 1, 1]}
  - {t: 30, position: [0, 1, 1]}
  - {t: 35, position: [0, 0, 1]}
)";

struct Square {
  double iae = 0.0;      // integral of the controller's |position error| over the four corners [m s]
  double start_s = 0.0;  // vehicle time of the first corner
  std::size_t samples = 0;
};

// From the controller's statuses (vehicle time, like the truth): the set-point it tracked and its
// error, from the first corner on. Corner times differ between runs; errors relative to them do not.
Square analyse_square(const std::filesystem::path& logger_dir) {
  const auto t = pf::report::CsvTable::load((logger_dir / "pf_controller_status.csv").string());
  const auto stamp = t.column("stamp_ns"), mode = t.column("mode"), rx = t.column("reference_position_x"),
             ex = t.column("position_error_x"), ey = t.column("position_error_y"),
             ez = t.column("position_error_z");
  Square q;
  std::optional<double> start;
  double prev = 0.0;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double s = static_cast<double>(t.integer(i, stamp)) * 1e-9;
    if (!start && t.integer(i, mode) == 1 && t.number(i, rx) > 0.5) start = prev = s;
    if (!start || s - *start > kSquareS) continue;
    q.iae += (std::abs(t.number(i, ex)) + std::abs(t.number(i, ey)) + std::abs(t.number(i, ez))) * (s - prev);
    prev = s;
    ++q.samples;
  }
  q.start_s = start.value_or(0.0);
  return q;
}

// Starts the three hosts' shares of services/launch/lab_hover.yaml (each inside its namespace
// when `lab` is given, else all on loopback), waits for the vehicle's to end the flight, then
// stops the other two by PID.
// `env` (VAR=value) goes to every host's launcher, so to every process of the stack.
void fly(const std::filesystem::path& dir, int domain, Lab* lab, const std::function<void()>& during = {},
         const std::string& seconds = kFlightSeconds, const std::string& mission = "hover",
         const std::vector<std::string>& env = {}) {
  std::map<std::string, std::unique_ptr<Process>> launchers;
  std::filesystem::create_directories(dir);
  write_file(dir / "controller.yaml", "failsafe: {pose_timeout_s: 0.3, imu_timeout_s: 0.3}\n");
  for (const std::string host : {"ground", "mocap", "vehicle"}) {
    std::vector<std::string> argv;
    if (lab) argv = {source("tools/labnet"), "exec", host, "--name", lab->name(), "--"};
    argv.push_back("/usr/bin/env");
    argv.insert(argv.end(), env.begin(), env.end());
    argv.insert(argv.end(), {bin("pf-launch"), source("services/launch/lab_hover.yaml"), "--host", host,
                             "--root", source_root(), "--domain", std::to_string(domain), "--run-dir",
                             (dir / host).string(), "--var", "duration=" + seconds});
    // The controller's watchdogs as in the realtime fault tests: a loaded 2-core machine delays an
    // IMU sample past the shipped 0.05 s now and then, which is not what these tests are about.
    argv.insert(argv.end(), {"--var", "controller_config=" + (dir / "controller.yaml").string()});
    argv.insert(argv.end(), {"--var", "mission=" + mission});
    if (lab) {
      for (const std::string h : {"mocap", "ground", "vehicle"}) {
        argv.insert(argv.end(), {"--var", h + "_addr=" + lab->addr(h)});
      }
    } else {
      argv.insert(argv.end(), {"--var", "network=loopback"});
    }
    auto p = std::make_unique<Process>();
    ASSERT_TRUE(p->spawn(argv, dir / (host + ".launch.out"))) << host;
    launchers[host] = std::move(p);
  }
  if (during) during();
  const auto vehicle = launchers["vehicle"]->wait(Seconds(120.0));
  for (const std::string host : {"ground", "mocap"}) {
    launchers[host]->signal(SIGTERM);
    const auto st = launchers[host]->wait(Seconds(30.0));
    EXPECT_TRUE(exited_zero(st)) << host << ": " << (st ? describe_status(*st) : "still running") << "\n"
                                 << read_file(dir / (host + ".launch.out"));
  }
  ASSERT_TRUE(exited_zero(vehicle)) << (vehicle ? describe_status(*vehicle) : "still running") << "\n"
                                    << read_file(dir / "vehicle.launch.out")
                                    << read_file(dir / "ground" / "arm.log");
}

TEST(LabNetwork, ThreeHostsFlyTheHoverAndTheSquareLikeOneAndNothingLeavesTheNamespaces) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  const auto dir = fresh_dir("lab-network");
  const auto mission = dir / "hold_then_square.yaml";
  write_file(mission, kHoldThenSquare);

  // Loopback first: the reference flight, and proof that the capture sees RTPS where it flows.
  Hover single;
  {
    RtpsCapture lo("lo");
    ASSERT_TRUE(lo.ok()) << "AF_PACKET capture on lo: " << std::strerror(errno);
    ASSERT_NO_FATAL_FAILURE(
        fly(dir / "loopback", kLoopbackDomain, nullptr, {}, kSquareFlightSeconds, mission));
    EXPECT_GT(lo.rtps(), 1000u) << "the capture saw no RTPS on lo during a loopback flight";
    single = analyse(dir / "loopback" / "ground" / "logger");
  }

  Lab lab;
  std::string out;
  ASSERT_TRUE(lab.up(&out)) << out;
  std::vector<std::unique_ptr<RtpsCapture>> captures;
  for (const auto& i : real_interfaces()) {
    captures.push_back(std::make_unique<RtpsCapture>(i));
    ASSERT_TRUE(captures.back()->ok()) << "AF_PACKET capture on " << i;
  }
  ASSERT_NO_FATAL_FAILURE(fly(dir / "lab", kLabDomain, &lab, {}, kSquareFlightSeconds, mission));
  for (const auto& c : captures) {
    EXPECT_EQ(c->rtps(), 0u) << c->interface() << " carried RTPS (" << c->frames() << " frames in all)";
  }
  lab.down();

  const Hover multi = analyse(dir / "lab" / "ground" / "logger");
  const auto lab_log = read_file(dir / "lab" / "ground" / "controller.log");
  EXPECT_NE(lab_log.find("DDS network: lab"), std::string::npos) << lab_log;
  ASSERT_GT(single.samples, 1000u);
  ASSERT_GT(multi.samples, 1000u) << "the recorder on the ground station heard the vehicle's truth";
  RecordProperty("iae_loopback", std::to_string(single.iae));
  RecordProperty("iae_lab", std::to_string(multi.iae));
  std::cout << "hover IAE over " << kWindowS << " s from lift-off: loopback " << single.iae
            << " m s, three hosts " << multi.iae << " m s; settled p95 " << single.settled_p95_m << " / "
            << multi.settled_p95_m << " m\n";
  EXPECT_LT(multi.settled_p95_m, kHoverLimitM);
  EXPECT_NEAR(multi.iae, single.iae, 0.10 * single.iae)
      << "the three-host hover tracks unlike the loopback one";

  for (const auto& run : {"loopback", "lab"}) {
    const auto logger = dir / run / "ground" / "logger";
    const double lift = analyse(logger).lift_off_s, corner = analyse_square(logger).start_s;
    ASSERT_GT(lift, 0.0) << run;
    ASSERT_GT(corner, 0.0) << run << ": no corner of the square in the controller's statuses";
    ASSERT_GE(corner, lift + kWindowS) << run << ": the first corner came before the hover's window was over";
  }
  const Square single_square = analyse_square(dir / "loopback" / "ground" / "logger");
  const Square multi_square = analyse_square(dir / "lab" / "ground" / "logger");
  ASSERT_GT(single_square.samples, 1000u);
  ASSERT_GT(multi_square.samples, 1000u);
  RecordProperty("square_iae_loopback", std::to_string(single_square.iae));
  RecordProperty("square_iae_lab", std::to_string(multi_square.iae));
  std::cout << "square IAE over its " << kSquareS << " s: loopback " << single_square.iae
            << " m s, three hosts " << multi_square.iae << " m s\n";
  EXPECT_NEAR(multi_square.iae, single_square.iae, 0.10 * single_square.iae)
      << "the three-host square tracks unlike the loopback one";
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The pid pf-launch logged for one of its processes ("started 'NAME' pid N"), newest first.
std::optional<pid_t> launched_pid(const std::filesystem::path& launch_log, const std::string& name) {
  const std::string text = read_file(launch_log), key = "started '" + name + "' pid ";
  const auto at = text.rfind(key);
  if (at == std::string::npos) return std::nullopt;
  return static_cast<pid_t>(std::stol(text.substr(at + key.size())));
}

// The two discovery servers of lab_hover.yaml (ground station, mocap PC), lost mid-hover: the matches
// already made stay, so the flight goes on; with one server stopped (SIGSTOP) a newcomer joins
// through the other; with the other stopped too and the first SIGKILLed, pf-launch respawns it, it
// waits out its predecessor's lease and serves, and a newcomer joins through it (times printed).
TEST(LabNetwork, DiscoveryServersLostMidFlightChangeNothingAndNewcomersJoinThroughTheOther) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  const auto dir = fresh_dir("lab-restart");
  Lab lab;
  std::string out;
  ASSERT_TRUE(lab.up(&out)) << out;
  // A newcomer on the mocap PC asks for the vehicle: the time until it hears the first status.
  const auto late_joiner = [&](const std::string& label, double* seconds) {
    const auto start = Clock::now();
    const int rc =
        run_program({source("tools/labnet"), "exec", "mocap", "--name", lab.name(), "--", "/usr/bin/env",
                     "PF_DDS_NETWORK=lab", "PF_DDS_ADDRESS=" + lab.addr("mocap"),
                     "PF_DDS_DISCOVERY_SERVERS=" + lab.addr("ground") + ":11811", bin("pf-vehicle-ctl"),
                     "status", "--timeout", "20", "--domain", std::to_string(kRestartDomain)},
                    dir / (label + ".out"), dir / (label + ".err"), Seconds(60.0));
    *seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return rc;
  };
  double both_s = -1.0, second_stopped_s = -1.0, restarted_s = -1.0, serving_after_s = -1.0;
  int both_rc = -1, second_stopped_rc = -1, restarted_rc = -1;
  ASSERT_NO_FATAL_FAILURE(fly(
      dir, kRestartDomain, &lab,
      [&] {
        const auto ground_log = dir / "ground" / "launch.log", mocap_log = dir / "mocap" / "launch.log";
        // Armed, climbed and settled (the hover's settled window starts 6 s after lift-off).
        const auto deadline = Clock::now() + Seconds(60.0);
        while (read_file(ground_log).find("arm: vehicle armed") == std::string::npos &&
               Clock::now() < deadline) {
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        std::this_thread::sleep_for(std::chrono::seconds(6));
        both_rc = late_joiner("late-both", &both_s);
        const auto second = launched_pid(mocap_log, "discovery2");
        ASSERT_TRUE(second) << read_file(mocap_log);
        ASSERT_EQ(::kill(*second, SIGSTOP), 0) << "pf-discovery --id 1, pid " << *second;
        second_stopped_rc = late_joiner("late-second-stopped", &second_stopped_s);
        const auto first = launched_pid(ground_log, "discovery");
        ASSERT_TRUE(first) << read_file(ground_log);
        ASSERT_EQ(::kill(*first, SIGKILL), 0) << "pf-discovery --id 0, pid " << *first;
        const auto killed_at = Clock::now();
        // pf-launch respawns it 0.5 s later; it serves once its predecessor's lease is over.
        const auto server_log = dir / "ground" / "discovery.log";
        const auto serving = [&] {
          return occurrences(read_file(server_log), "discovery server 0 on ") >= 2;
        };
        while (!serving() && Clock::now() < deadline) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        const bool respawned = launched_pid(ground_log, "discovery") != first && serving();
        serving_after_s = std::chrono::duration<double>(Clock::now() - killed_at).count();
        if (respawned) restarted_rc = late_joiner("late-restarted", &restarted_s);
        ::kill(*second, SIGCONT);
        ASSERT_TRUE(respawned) << "pf-discovery was not respawned, or does not serve:\n"
                               << read_file(ground_log) << read_file(server_log);
      },
      "32"));
  lab.down();
  for (const auto& [label, rc] :
       {std::pair<std::string, int>{"late-both", both_rc}, {"late-second-stopped", second_stopped_rc}}) {
    EXPECT_EQ(rc, 0) << label << ": the newcomer never heard the vehicle:\n"
                     << read_file(dir / (label + ".out")) << read_file(dir / (label + ".err"));
  }
  EXPECT_EQ(restarted_rc, 0) << "the newcomer never heard the vehicle through the restarted server:\n"
                             << read_file(dir / "late-restarted.out")
                             << read_file(dir / "late-restarted.err");
  std::cout << "late joiner's first vehicle status: " << both_s << " s with both servers, "
            << second_stopped_s << " s with the second stopped, " << restarted_s
            << " s through the first alone after its SIGKILL and respawn (serving again " << serving_after_s
            << " s after the SIGKILL)\n";
  RecordProperty("late_join_both_s", std::to_string(both_s));
  RecordProperty("late_join_second_stopped_s", std::to_string(second_stopped_s));
  RecordProperty("late_join_restarted_s", std::to_string(restarted_s));
  RecordProperty("restarted_serving_after_s", std::to_string(serving_after_s));
  // The respawned server waited out its predecessor's lease (it logs why).
  EXPECT_NE(read_file(dir / "ground" / "discovery.log").find("so that they take this one as new"),
            std::string::npos);
  // A bound a loaded machine holds; the times themselves are printed.
  EXPECT_LT(second_stopped_s, 15.0);
  EXPECT_LT(restarted_s, 15.0);

  // No FAILSAFE while the plant ran: the last IMU sample of the run ends every flight in one.
  const auto truth = pf::report::CsvTable::load((dir / "ground" / "logger" / "pf_sim_truth.csv").string());
  const uint64_t end_ns = truth.integer(truth.rows() - 1, truth.column("stamp_ns"));
  const auto status =
      pf::report::CsvTable::load((dir / "ground" / "logger" / "pf_controller_status.csv").string());
  const auto mode = status.column("mode"), stamp = status.column("stamp_ns");
  std::size_t failsafe = 0;
  for (std::size_t i = 0; i < status.rows(); ++i) {
    failsafe += status.integer(i, mode) == 2 && status.integer(i, stamp) < end_ns ? 1 : 0;
  }
  EXPECT_EQ(failsafe, 0u)
      << "controller statuses in FAILSAFE during the flight: the server's loss broke the loop";
  const Hover h = analyse(dir / "ground" / "logger");
  EXPECT_LT(h.settled_p95_m, kHoverLimitM);
}

// DDS-Security across the lab: the three hosts fly the hover with every participant authenticated
// and encrypted, discovering through their peers (Fast DDS 2.9 has no secure discovery server:
// lab_hover.yaml's servers idle and say why), while a fourth host on the same bridge, a rogue
// without credentials, listens and tries a KILL. A credentialed pf-topic on that rogue host hears
// the vehicle, so the rogue was on a working network.
TEST(LabNetwork, SecureAcrossHostsARogueHostHearsNothingAndKillsNothing) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  const auto dir = fresh_dir("lab-secure");
  const auto sec = dir / "sec";
  ASSERT_EQ(run_program({source("tools/security"), "init", sec.string()}, dir / "init.out", dir / "init.err",
                        Seconds(120.0)),
            0)
      << read_file(dir / "init.err");
  Lab lab;
  std::string out;
  ASSERT_TRUE(lab.up(&out, "", "mocap ground vehicle rogue")) << out;
  const std::string domain = std::to_string(kSecureDomain);
  // A program on the rogue host. It announces itself by unicast to every participant port of every
  // host, as the secure stack's participants do (Fast DDS 2.9 has no secure discovery server), so
  // each of them hears it and must refuse it.
  std::string peers;
  for (const std::string h : {"mocap", "ground", "vehicle", "rogue"}) {
    peers += (peers.empty() ? "" : ",") + lab.addr(h);
  }
  const auto on_rogue = [&](std::vector<std::string> env, const std::vector<std::string>& program,
                            const std::string& label, double timeout_s) {
    std::vector<std::string> argv = {source("tools/labnet"),
                                     "exec",
                                     "rogue",
                                     "--name",
                                     lab.name(),
                                     "--",
                                     "/usr/bin/env",
                                     "PF_DDS_NETWORK=lab",
                                     "PF_DDS_ADDRESS=" + lab.addr("rogue"),
                                     "PF_DDS_PEERS=" + peers};
    argv.insert(argv.end(), env.begin(), env.end());
    argv.insert(argv.end(), program.begin(), program.end());
    return run_program(argv, dir / (label + ".out"), dir / (label + ".err"), Seconds(timeout_s));
  };
  int rogue_echo = 0, rogue_kill = 0, credentialed_echo = -1;
  ASSERT_NO_FATAL_FAILURE(
      fly(dir, kSecureDomain, &lab,
          [&] {
            const auto deadline = Clock::now() + Seconds(60.0);
            while (read_file(dir / "ground" / "launch.log").find("arm: vehicle armed") == std::string::npos &&
                   Clock::now() < deadline) {
              std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
            // Given 8 s to hear one sample: run_program kills it then (-1).
            rogue_echo = on_rogue({}, {bin("pf-topic"), "echo", "pf/sim/truth", "--once", "--domain", domain},
                                  "rogue-echo", 8.0);
            rogue_kill = on_rogue({}, {bin("pf-vehicle-ctl"), "kill", "--timeout", "3", "--domain", domain},
                                  "rogue-kill", 30.0);
            credentialed_echo =
                on_rogue({"PF_DDS_SECURITY=" + sec.string()},
                         {bin("pf-topic"), "echo", "pf/sim/truth", "--count", "5", "--domain", domain},
                         "credentialed-echo", 30.0);
          },
          "24", "hover", {"PF_DDS_SECURITY=" + sec.string()}));
  lab.down();
  EXPECT_EQ(rogue_echo, -1) << "the rogue's pf-topic ended: it heard the secure domain?\n"
                            << read_file(dir / "rogue-echo.out") << read_file(dir / "rogue-echo.err");
  EXPECT_EQ(read_file(dir / "rogue-echo.out").find("position"), std::string::npos)
      << read_file(dir / "rogue-echo.out");
  EXPECT_NE(rogue_kill, 0) << "a KILL without credentials was confirmed:\n"
                           << read_file(dir / "rogue-kill.out");
  EXPECT_EQ(credentialed_echo, 0) << "a credentialed pf-topic on the rogue host heard nothing:\n"
                                  << read_file(dir / "credentialed-echo.out")
                                  << read_file(dir / "credentialed-echo.err");

  const auto log = dir / "ground" / "logger";
  const auto status_csv = pf::report::CsvTable::load((log / "pf_vehicle_status.csv").string());
  const auto arming = status_csv.column("arming");
  ASSERT_GT(status_csv.rows(), 50u);
  const auto sender = status_csv.column("last_control_sender");
  std::size_t armed = 0;
  for (std::size_t i = 0; i < status_csv.rows(); ++i) {
    ASSERT_NE(status_csv.integer(i, arming), pf::msg::ARMING_KILLED) << "row " << i;
    if (status_csv.integer(i, arming) != pf::msg::ARMING_ARMED) continue;
    ++armed;
    EXPECT_EQ(status_csv.text(i, sender), "pf-launch") << "row " << i << ": the vehicle obeyed someone else";
  }
  EXPECT_GT(armed, 50u) << "the recorder holds no armed flight";
  // The vehicle's own statuses say whom it obeyed; the ARM itself may miss this recorder (the
  // secure handshakes of three hosts at once can outlast the arm tool here).
  expect_only_the_launchers_arm(pf::report::CsvTable::load((log / "pf_vehicle_control.csv").string()), false);
  const Hover h = analyse(log);
  ASSERT_GT(h.samples, 1000u) << "the secure recorder on the ground station heard the vehicle's truth";
  EXPECT_LT(h.settled_p95_m, kHoverLimitM);
  const std::string controller_log = read_file(dir / "ground" / "controller.log");
  EXPECT_NE(controller_log.find("DDS-Security: identity 'pf-controller'"), std::string::npos)
      << controller_log;
  EXPECT_NE(controller_log.find("discovery through the peers"), std::string::npos) << controller_log;
  EXPECT_NE(read_file(dir / "ground" / "discovery.log").find("no server is needed"), std::string::npos)
      << read_file(dir / "ground" / "discovery.log");
}

}  // namespace
}  // namespace pf::test

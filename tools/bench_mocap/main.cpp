// pf-bench-mocap: pf-mocap's cost as a bridge. pf-mocap-emulator serves N synthetic bodies at R Hz
// over NatNet or VRPN on 127.0.0.1; pf-mocap (one process, N bodies -> N vehicles) publishes them;
// this program reads pf/mocap/pose and measures, per pose, packet received (the pose's stamp: the
// client's receive time, the emulator reporting zero latency) -> pose published (the DDS source
// timestamp), plus pf-mocap's CPU over the window. Both clocks are this host's CLOCK_REALTIME.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "dds/app.hpp"
#include "realtime_stack.hpp"

namespace {

using namespace pf::test::rt;

double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stoull(f);
    if (i == 15) stime = std::stoull(f);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

int detection(const std::string& protocol, int runs, double pose_timeout_s, int domain, int port,
              const std::string& bin_dir, const std::string& out_path) {
  std::vector<double> detection_ms;
  nlohmann::json per_run = nlohmann::json::array();
  for (int run = 0; run < runs; ++run) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("pf-bench-mocap-detect-" + std::to_string(getpid()) + "-" + std::to_string(run));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "controller.yaml") << "failsafe: {pose_timeout_s: " << pose_timeout_s << "}\n";
    std::ofstream(dir / "mocap.yaml")
        << "type: " << protocol << "\nclock: realtime\nbodies: [{name: quad, vehicle: 1}]\n"
        << (protocol == "natnet" ? "natnet: {command_port: " : "vrpn: {port: ") << port << "}\n";
    Observer observer(domain);
    StackOptions o;
    o.dir = dir;
    o.bin_dir = bin_dir;
    o.domain = domain;
    o.controller_config = (dir / "controller.yaml").string();
    o.mocap_config = (dir / "mocap.yaml").string();
    o.plant_duration_s = 60;
    o.services = {Service::Plant, Service::Controller, Service::Mocap, Service::Setpoint};
    RealtimeStack stack(o);
    Process emulator;
    // Silent 9 s after the plant's first truth: armed, climbed and hovering by then.
    emulator.spawn(
        {(std::filesystem::path(bin_dir) / "pf-mocap-emulator").string(), protocol, "--port",
         std::to_string(port), "--body", "quad:1", "--stop-after", "9", "--domain", std::to_string(domain)},
        dir / "emulator.log");
    std::string error;
    if (!stack.start_all(&error) || stack.arm(60.0) != 0) {
      std::fprintf(stderr, "pf-bench-mocap: run %d: the stack did not start or arm (%s)\n", run,
                   error.c_str());
      return 1;
    }
    const auto failsafe = observer.probe_controller(
        [](const pf::msg::ControllerStatus& c) { return c.mode() == pf::msg::MODE_FAILSAFE; });
    if (!observer.wait_fired(failsafe, Seconds(40))) {
      std::fprintf(stderr, "pf-bench-mocap: run %d: no failsafe\n", run);
      return 1;
    }
    const auto fired = observer.read(failsafe);
    const auto snap = observer.snapshot();
    const double ms = std::chrono::duration<double, std::milli>(*fired.fired_at - *snap.last_pose_at).count();
    detection_ms.push_back(ms);
    per_run.push_back({{"detection_ms", ms}, {"reason", fired.what}});
    std::printf("run %d: last pose -> FAILSAFE %.1f ms (%.1f frames at 100 Hz): %s\n", run + 1, ms, ms / 10.0,
                fired.what.c_str());
    std::fflush(stdout);
    stack.stop_all(Seconds(10));
    emulator.signal(SIGTERM);
    emulator.wait(Seconds(10));
    std::filesystem::remove_all(dir);
  }
  const double p50 = percentile(detection_ms, 0.5), worst = percentile(detection_ms, 1.0);
  std::printf(
      "pf-mocap %s silenced, pose timeout %.3f s: detection p50 %.1f ms (%.1f frames), max %.1f ms over %d "
      "runs\n",
      protocol.c_str(), pose_timeout_s, p50, p50 / 10.0, worst, runs);
  if (!out_path.empty()) {
    std::ofstream(out_path) << nlohmann::json{{"protocol", protocol},
                                              {"pose_timeout_s", pose_timeout_s},
                                              {"detection_ms_p50", p50},
                                              {"detection_ms_max", worst},
                                              {"runs", per_run}}
                                   .dump(2)
                            << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pf-bench-mocap: pf-mocap latency (packet received -> pose published) and CPU",
               "pf-bench-mocap"};
  std::string protocol = "natnet", out_path, bin_dir;
  double rate_hz = 360.0, seconds = 10.0, warmup_s = 2.0;
  int bodies = 10, domain = 90, port = 20090;
  app.add_option("--protocol", protocol, "natnet | vrpn")
      ->check(CLI::IsMember({"natnet", "vrpn"}))
      ->capture_default_str();
  app.add_option("--rate", rate_hz, "Frames per second")->capture_default_str();
  app.add_option("--bodies", bodies, "Rigid bodies (one vehicle each)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--seconds", seconds, "Measurement window")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain")->capture_default_str();
  app.add_option("--port", port, "Emulator port on 127.0.0.1")->capture_default_str();
  app.add_option("--bin", bin_dir, "build/bin")->required();
  app.add_option("--json", out_path, "Write the results here");
  int detection_runs = 0;
  double pose_timeout_s = 0.1;
  app.add_option(
      "--detection", detection_runs,
      "Instead: fly N realtime hovers with the mocap through the emulator, silence it mid-flight and "
      "time last pose -> controller FAILSAFE (the stack at 100 Hz mocap)");
  app.add_option("--pose-timeout", pose_timeout_s, "--detection: the controller's failsafe.pose_timeout_s")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (detection_runs > 0)
    return detection(protocol, detection_runs, pose_timeout_s, domain, port, bin_dir, out_path);

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pf-bench-mocap-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::vector<std::string> emulator_args = {(std::filesystem::path(bin_dir) / "pf-mocap-emulator").string(),
                                            protocol,
                                            "--synthetic",
                                            "--rate",
                                            std::to_string(rate_hz),
                                            "--port",
                                            std::to_string(port),
                                            "--domain",
                                            std::to_string(domain)};
  std::string yaml = "type: " + protocol + "\nclock: realtime\nbodies:\n";
  for (int i = 1; i <= bodies; ++i) {
    emulator_args.insert(emulator_args.end(),
                         {"--body", "body" + std::to_string(i) + ":" + std::to_string(i)});
    yaml += "  - {name: body" + std::to_string(i) + ", vehicle: " + std::to_string(i) + "}\n";
  }
  yaml += protocol == "natnet" ? "natnet: {command_port: " + std::to_string(port) + "}\n"
                               : "vrpn: {port: " + std::to_string(port) + "}\n";
  { std::ofstream(dir / "mocap.yaml") << yaml; }

  std::mutex mutex;
  std::vector<double> latency_us;
  std::vector<uint64_t> per_vehicle(static_cast<std::size_t>(bodies) + 1, 0);
  bool measuring = false;
  pf::dds::Participant participant(static_cast<uint32_t>(domain), "pf-bench-mocap");
  auto reader = participant.make_reader_with_info<pf::msg::MocapPosePubSubType>(
      pf::dds::kMocapPose,
      [&](const pf::msg::MocapPose& p, const eprosima::fastdds::dds::SampleInfo& info) {
        const auto& ts = info.source_timestamp;
        const int64_t published = static_cast<int64_t>(ts.seconds()) * 1'000'000'000 + ts.nanosec();
        std::lock_guard lock(mutex);
        if (!measuring) return;
        latency_us.push_back(static_cast<double>(published - static_cast<int64_t>(p.stamp_ns())) * 1e-3);
        if (p.vehicle_id() < per_vehicle.size()) ++per_vehicle[p.vehicle_id()];
      },
      pf::dds::QosSet::Realtime);

  Process emulator, mocap;
  if (!emulator.spawn(emulator_args, dir / "emulator.log") ||
      !mocap.spawn({(std::filesystem::path(bin_dir) / "pf-mocap").string(), "--config",
                    (dir / "mocap.yaml").string(), "--clock", "realtime", "--domain", std::to_string(domain)},
                   dir / "mocap.log")) {
    std::fprintf(stderr, "pf-bench-mocap: cannot start the emulator or pf-mocap\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(warmup_s));
  const double cpu0 = cpu_seconds(mocap.pid());
  const auto t0 = Clock::now();
  {
    std::lock_guard lock(mutex);
    measuring = true;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  {
    std::lock_guard lock(mutex);
    measuring = false;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const double cpu = cpu_seconds(mocap.pid()) - cpu0;
  const bool alive = mocap.running() && emulator.running();
  mocap.signal(SIGTERM);
  emulator.signal(SIGTERM);
  mocap.wait(Seconds(10));
  emulator.wait(Seconds(10));

  std::lock_guard lock(mutex);
  const double expected = rate_hz * seconds * bodies;
  uint64_t min_per_body = UINT64_MAX;
  for (int i = 1; i <= bodies; ++i)
    min_per_body = std::min(min_per_body, per_vehicle[static_cast<std::size_t>(i)]);
  nlohmann::json j = {{"protocol", protocol},
                      {"rate_hz", rate_hz},
                      {"bodies", bodies},
                      {"seconds", wall},
                      {"poses", latency_us.size()},
                      {"poses_expected", expected},
                      {"min_poses_per_body", min_per_body},
                      {"latency_us_p50", percentile(latency_us, 0.50)},
                      {"latency_us_p99", percentile(latency_us, 0.99)},
                      {"latency_us_p999", percentile(latency_us, 0.999)},
                      {"latency_us_max", percentile(latency_us, 1.0)},
                      {"pf_mocap_cpu_percent", 100.0 * cpu / wall},
                      {"processes_alive", alive}};
  std::printf(
      "pf-mocap %s, %d bodies at %.0f Hz, %.1f s: %zu poses (%.1f %% of %.0f), received -> published p50 "
      "%.1f us, "
      "p99 %.1f us, p99.9 %.1f us, max %.1f us; pf-mocap CPU %.1f %% of one core\n",
      protocol.c_str(), bodies, rate_hz, wall, latency_us.size(), 100.0 * latency_us.size() / expected,
      expected, j["latency_us_p50"].get<double>(), j["latency_us_p99"].get<double>(),
      j["latency_us_p999"].get<double>(), j["latency_us_max"].get<double>(),
      j["pf_mocap_cpu_percent"].get<double>());
  if (!out_path.empty()) std::ofstream(out_path) << j.dump(2) << "\n";
  std::filesystem::remove_all(dir);
  return alive && !latency_us.empty() ? 0 : 1;
}

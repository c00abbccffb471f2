// pf-bench-pingpong: the round trip of one closed-loop step with nothing else in it. This process
// publishes an ImuState on pf/vehicle/imu, a child process (itself, --pong) answers each with an
// ActuatorCommand on pf/vehicle/command, and the time from write to answer is measured here on one
// steady clock. The topics, their QoS profiles and the participant profile are the stack's own
// (lockstep: reliable over shared memory; realtime: its realtime QoS over UDPv4 127.0.0.1), so the
// result is what DDS itself costs a step of pf-plant and pf-controller.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "dds/app.hpp"

namespace {

using pf::dds::QosSet;
constexpr uint32_t kVehicle = 1;

QosSet parse_qos(const std::string& name) {
  if (name == "lockstep") return QosSet::Lockstep;
  if (name == "realtime") return QosSet::Realtime;
  throw std::invalid_argument("--qos must be lockstep or realtime, not '" + name + "'");
}

// The controller's side: every IMU sample is answered at once with the command it would send.
int pong(uint32_t domain, QosSet qos) {
  pf::dds::Participant participant(domain, "pf-bench-pong", pf::dds::participant_profile_for(qos));
  auto writer = participant.make_writer<pf::msg::ActuatorCommandPubSubType>(pf::dds::kCommand, qos);
  pf::msg::ActuatorCommand answer;
  answer.vehicle_id(kVehicle);
  auto reader = participant.make_reader<pf::msg::ImuStatePubSubType>(
      pf::dds::kImu,
      [&](const pf::msg::ImuState& imu) {
        answer.stamp_ns(imu.stamp_ns());
        answer.state_stamp_ns(imu.stamp_ns());
        answer.seq(imu.seq());
        writer.write(answer);
      },
      qos);
  while (!pf::dds::StopSignal::wait_for(std::chrono::milliseconds(100))) {
  }
  return 0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

struct Inbox {
  std::mutex mutex;
  std::condition_variable cv;
  uint64_t last_seq = UINT64_MAX;
};

int ping(uint32_t domain, QosSet qos, const std::string& qos_name, int count, int warmup, double timeout_s,
         const std::string& json_path) {
  // The child is started by this process and stopped by its PID, nothing else.
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    const std::string domain_text = std::to_string(domain);
    execl("/proc/self/exe", "pf-bench-pingpong", "--pong", "--domain", domain_text.c_str(), "--qos",
          qos_name.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  auto stop_child = [child] {
    kill(child, SIGTERM);
    int status = 0;
    waitpid(child, &status, 0);
  };
  try {
    pf::dds::Participant participant(domain, "pf-bench-ping", pf::dds::participant_profile_for(qos));
    Inbox inbox;
    auto reader = participant.make_reader<pf::msg::ActuatorCommandPubSubType>(
        pf::dds::kCommand,
        [&](const pf::msg::ActuatorCommand& c) {
          {
            std::lock_guard lock(inbox.mutex);
            inbox.last_seq = c.seq();
          }
          inbox.cv.notify_all();
        },
        qos);
    auto writer = participant.make_writer<pf::msg::ImuStatePubSubType>(pf::dds::kImu, qos);
    if (!writer.wait_for_matched(1, std::chrono::seconds(20)) ||
        !reader.wait_for_matched(1, std::chrono::seconds(20)))
      throw std::runtime_error("the pong process did not match within 20 s");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let discovery settle on both sides
    pf::msg::ImuState imu;
    imu.vehicle_id(kVehicle);
    std::vector<double> rtt_us;
    rtt_us.reserve(static_cast<std::size_t>(count));
    uint64_t lost = 0;
    for (int i = 0; i < warmup + count && !pf::dds::StopSignal::requested(); ++i) {
      const uint64_t seq = static_cast<uint64_t>(i);
      imu.seq(seq);
      imu.stamp_ns(seq * 2'000'000);
      const auto sent = std::chrono::steady_clock::now();
      writer.write(imu);
      std::unique_lock lock(inbox.mutex);
      const bool answered = inbox.cv.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                              [&] { return inbox.last_seq == seq; });
      const auto back = std::chrono::steady_clock::now();
      if (!answered) {
        ++lost;  // best effort (realtime) may lose one; lockstep never should
        continue;
      }
      if (i >= warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(back - sent).count());
    }
    stop_child();
    const nlohmann::json result = {
        {"benchmark", "dds-pingpong"},
        {"qos", qos_name},
        {"participant_profile", pf::dds::participant_profile_for(qos)},
        {"topics", {pf::dds::kImu, pf::dds::kCommand}},
        {"round_trips", rtt_us.size()},
        {"lost", lost},
        {"p50_us", percentile(rtt_us, 0.5)},
        {"p90_us", percentile(rtt_us, 0.9)},
        {"p99_us", percentile(rtt_us, 0.99)},
        {"p999_us", percentile(rtt_us, 0.999)},
        {"max_us", rtt_us.empty() ? NAN : *std::max_element(rtt_us.begin(), rtt_us.end())},
    };
    std::printf("ping-pong (%s QoS, %s): %zu round trips, p50 %.1f us, p99 %.1f us, max %.1f us, %llu lost\n",
                qos_name.c_str(), pf::dds::participant_profile_for(qos), rtt_us.size(),
                result["p50_us"].get<double>(), result["p99_us"].get<double>(),
                result["max_us"].get<double>(), static_cast<unsigned long long>(lost));
    if (!json_path.empty()) {
      std::ofstream out(json_path);
      if (!out) throw std::runtime_error("cannot write " + json_path);
      out << result.dump(2) << "\n";
    }
    if (rtt_us.empty()) throw std::runtime_error("no round trip completed");
    return 0;
  } catch (...) {
    stop_child();
    throw;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pf-bench-pingpong: a plain Fast DDS round trip (ImuState out, ActuatorCommand back) on the stack's "
      "own "
      "topics and QoS, between this process and a child it starts"};
  uint32_t domain = 91;
  std::string qos_name = "lockstep";
  int count = 20000;
  int warmup = 500;
  double timeout_s = 1.0;
  std::string json_path;
  bool is_pong = false;
  app.add_option("--domain", domain, "DDS domain, 0..232 (use one nothing else is on)")
      ->check(CLI::Range(0, 232));
  app.add_option("--qos", qos_name,
                 "lockstep (reliable, shared memory) or realtime (best effort, UDPv4 loopback)");
  app.add_option("--count", count, "measured round trips")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "round trips before measuring")->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", timeout_s, "seconds to wait for one answer before counting it lost")
      ->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "also write the result as JSON to this file");
  app.add_flag("--pong", is_pong, "run the answering side (started by the measuring side)")->group("");
  CLI11_PARSE(app, argc, argv);
  return pf::dds::guarded_main(is_pong ? "pf-bench-pong" : "pf-bench-pingpong", [&] {
    pf::dds::setup_logging(is_pong ? "pf-bench-pong" : "pf-bench-pingpong", "warn");
    const QosSet qos = parse_qos(qos_name);
    return is_pong ? pong(domain, qos) : ping(domain, qos, qos_name, count, warmup, timeout_s, json_path);
  });
}

// pf-bench-pingpong: the round trip of one closed-loop step with nothing else in it. This process
// publishes an ImuState on pf/vehicle/imu, a child process (itself, --pong) answers each with an
// ActuatorCommand on pf/vehicle/command, and the time from write to answer is measured here on one
// steady clock. The topics, their QoS profiles and the participant profile are the stack's own
// (lockstep: reliable over shared memory; realtime: its realtime QoS over UDPv4 127.0.0.1), so the
// result is what DDS itself costs a step of pf-plant and pf-controller. With --listener a third
// process (itself, --listen) reads both topics as the stack's recorder does (its QoS, its
// participant profile) and does nothing else: what the recorder's readers alone cost the loop.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>
#include <vector>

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
// Its IMU reader comes only once `readers` readers match its command writer, so the measuring
// side, which waits for its IMU readers, starts when every reader of both topics is there.
int pong(uint32_t domain, QosSet qos, int readers) {
  pf::dds::Participant participant(domain, "pf-bench-pong", pf::dds::participant_profile_for(qos));
  auto writer = participant.make_writer<pf::msg::ActuatorCommandPubSubType>(pf::dds::kCommand, qos);
  if (!writer.wait_for_matched(readers, std::chrono::seconds(20)))
    throw std::runtime_error("pong: " + std::to_string(readers) +
                             " command reader(s) did not match within 20 s");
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

// The recorder's readers of both topics, and nothing done with the samples but counting them.
int listen(uint32_t domain, QosSet qos) {
  const QosSet as_recorder = qos == QosSet::Realtime ? QosSet::RealtimeRecorder : qos;
  pf::dds::Participant participant(domain, "pf-bench-listener",
                                   pf::dds::participant_profile_for(as_recorder));
  std::atomic<uint64_t> heard{0};
  auto imu = participant.make_reader<pf::msg::ImuStatePubSubType>(
      pf::dds::kImu, [&](const pf::msg::ImuState&) { heard.fetch_add(1, std::memory_order_relaxed); },
      as_recorder);
  auto command = participant.make_reader<pf::msg::ActuatorCommandPubSubType>(
      pf::dds::kCommand,
      [&](const pf::msg::ActuatorCommand&) { heard.fetch_add(1, std::memory_order_relaxed); }, as_recorder);
  while (!pf::dds::StopSignal::wait_for(std::chrono::milliseconds(100))) {
  }
  return heard.load() > 0 ? 0 : 1;
}

// Starts this program again with `args` (a child of this process, stopped by its PID only).
pid_t start_self(const std::vector<std::string>& args) {
  std::vector<char*> argv{const_cast<char*>("pf-bench-pingpong")};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("fork failed");
  if (child == 0) {
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  return child;
}

// Its exit status (-1 if it did not exit on its own terms).
int stop(pid_t child) {
  if (child <= 0) return 0;
  kill(child, SIGTERM);
  int status = 0;
  if (waitpid(child, &status, 0) != child || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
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
         bool listener, const std::string& json_path) {
  // The children are started by this process and stopped by their PIDs, nothing else.
  const std::string domain_text = std::to_string(domain);
  const int readers = listener ? 2 : 1;
  pid_t listener_child = -1;
  const pid_t child = start_self(
      {"--pong", "--domain", domain_text, "--qos", qos_name, "--readers", std::to_string(readers)});
  auto stop_child = [&] {
    stop(child);
    stop(listener_child);
  };
  try {
    if (listener) listener_child = start_self({"--listen", "--domain", domain_text, "--qos", qos_name});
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
    if (!writer.wait_for_matched(readers, std::chrono::seconds(20)) ||
        !reader.wait_for_matched(1, std::chrono::seconds(20)))
      throw std::runtime_error(listener ? "the pong and listener processes did not match within 20 s"
                                        : "the pong process did not match within 20 s");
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
    stop(child);
    const int listener_status = stop(std::exchange(listener_child, -1));
    if (listener && listener_status != 0)
      throw std::runtime_error("the listener process heard nothing (exit status " +
                               std::to_string(listener_status) + ")");
    const nlohmann::json result = {
        {"benchmark", "dds-pingpong"},
        {"qos", qos_name},
        {"participant_profile", pf::dds::participant_profile_for(qos)},
        {"topics", {pf::dds::kImu, pf::dds::kCommand}},
        {"listener", listener},
        {"round_trips", rtt_us.size()},
        {"lost", lost},
        {"p50_us", percentile(rtt_us, 0.5)},
        {"p90_us", percentile(rtt_us, 0.9)},
        {"p99_us", percentile(rtt_us, 0.99)},
        {"p999_us", percentile(rtt_us, 0.999)},
        {"max_us", rtt_us.empty() ? NAN : *std::max_element(rtt_us.begin(), rtt_us.end())},
    };
    std::printf(
        "ping-pong (%s QoS, %s%s): %zu round trips, p50 %.1f us, p99 %.1f us, max %.1f us, %llu lost\n",
        qos_name.c_str(), pf::dds::participant_profile_for(qos),
        listener ? ", a recorder's readers listening" : "", rtt_us.size(), result["p50_us"].get<double>(),
        result["p99_us"].get<double>(), result["max_us"].get<double>(),
        static_cast<unsigned long long>(lost));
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
  bool is_pong = false, is_listener = false, listener = false;
  int readers = 1;
  app.add_option("--domain", domain, "DDS domain, 0..232 (use one nothing else is on)")
      ->check(CLI::Range(0, 232));
  app.add_option("--qos", qos_name,
                 "lockstep (reliable, shared memory) or realtime (best effort, UDPv4 loopback)");
  app.add_option("--count", count, "measured round trips")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "round trips before measuring")->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", timeout_s, "seconds to wait for one answer before counting it lost")
      ->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "also write the result as JSON to this file");
  app.add_flag("--listener", listener,
               "a third process reads both topics as the stack's recorder does (its QoS and participant "
               "profile): the round trip with a recorder's readers matched");
  app.add_flag("--pong", is_pong, "run the answering side (started by the measuring side)")->group("");
  app.add_option("--readers", readers, "command readers the answering side waits for")->group("");
  app.add_flag("--listen", is_listener, "run the listening side (started by the measuring side)")->group("");
  CLI11_PARSE(app, argc, argv);
  const char* name = is_pong ? "pf-bench-pong" : is_listener ? "pf-bench-listener" : "pf-bench-pingpong";
  return pf::dds::guarded_main(name, [&] {
    pf::dds::setup_logging(name, "warn");
    const QosSet qos = parse_qos(qos_name);
    if (is_pong) return pong(domain, qos, readers);
    if (is_listener) return listen(domain, qos);
    return ping(domain, qos, qos_name, count, warmup, timeout_s, listener, json_path);
  });
}

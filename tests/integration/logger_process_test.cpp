// Runs the real pf-logger executable: READY on pf/health once its ready topic has a writer, the
// END handshake with --exit-on-end (exit code 0), and a clean SIGTERM shutdown.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "logger/mcap_sink.hpp"
#include "mcap/reader.hpp"
#include "passiflightPubSubTypes.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr auto kGuard = 30s;  // turns a hang into a failure; no duration is asserted
constexpr std::uint32_t kDomain = 154;

pid_t spawn(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

// Exit code of the child, or -1 if it did not exit normally within kGuard (then it is killed).
int wait_exit(pid_t pid) {
    const auto give_up = std::chrono::steady_clock::now() + kGuard;
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (std::chrono::steady_clock::now() > give_up) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            return -1;
        }
        std::this_thread::sleep_for(10ms);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class Observer {
public:
    explicit Observer(pf::dds::Participant& participant)
        : health_(participant.make_reader<pf::msg::NodeHealthPubSubType>(
              pf::dds::kHealth,
              [this](const pf::msg::NodeHealth& h) {
                  if (h.node() != "pf-logger") return;
                  std::lock_guard<std::mutex> lock(mutex_);
                  states_.push_back(h.state());
                  changed_.notify_all();
              })),
          acks_(participant.make_reader<pf::msg::LockstepAckPubSubType>(
              pf::dds::kLockstepAck, [this](const pf::msg::LockstepAck& a) {
                  if (a.node() != "logger") return;
                  std::lock_guard<std::mutex> lock(mutex_);
                  acks_seen_.push_back(a);
                  changed_.notify_all();
              })) {}

    bool wait_for_state(std::uint8_t state) {
        std::unique_lock<std::mutex> lock(mutex_);
        return changed_.wait_for(lock, kGuard, [&] {
            return std::find(states_.begin(), states_.end(), state) != states_.end();
        });
    }
    std::optional<pf::msg::LockstepAck> wait_for_ack() {
        std::unique_lock<std::mutex> lock(mutex_);
        if (!changed_.wait_for(lock, kGuard, [&] { return !acks_seen_.empty(); })) return std::nullopt;
        return acks_seen_.front();
    }
    void reset() {
        std::lock_guard<std::mutex> lock(mutex_);
        states_.clear();
        acks_seen_.clear();
    }

private:
    std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<std::uint8_t> states_;
    std::vector<pf::msg::LockstepAck> acks_seen_;
    pf::dds::Reader<pf::msg::NodeHealth> health_;
    pf::dds::Reader<pf::msg::LockstepAck> acks_;
};

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

// A clean stop (END with --exit-on-end, or SIGTERM) ends the MCAP file with the run's gap counts
// (all of summary.json's, none invented) and the recorder's QoS.
void expect_clean_stop_metadata(const fs::path& mcap_file, const nlohmann::json& summary) {
    pf::mcap::Reader reader;
    ASSERT_NO_THROW(reader.open(mcap_file)) << mcap_file;
    const auto& metadata = reader.metadata();
    ASSERT_EQ(metadata.count(pf::logger::kGapsMetadataName), 1u) << mcap_file;
    std::map<std::string, std::string> expected;
    for (const auto& [topic, entry] : summary["topics"].items()) expected[topic] = entry["gaps"].dump();
    EXPECT_EQ(metadata.at(pf::logger::kGapsMetadataName), expected);
    ASSERT_EQ(metadata.count(pf::logger::kRecorderMetadataName), 1u) << mcap_file;
    EXPECT_EQ(metadata.at(pf::logger::kRecorderMetadataName).at("qos"), "lockstep");
}

TEST(LoggerProcess, ReadyThenEndHandshakeThenExitAndSigtermShutdown) {
    const fs::path dir = fs::temp_directory_path() / ("pf_logger_process_" + std::to_string(::getpid()));
    fs::remove_all(dir);

    pf::dds::Participant participant(kDomain, "pf-logger-process-test");
    Observer observer(participant);
    auto clock = participant.make_writer<pf::msg::LockstepClockPubSubType>(pf::dds::kLockstepClock);
    auto imu = participant.make_writer<pf::msg::ImuStatePubSubType>(pf::dds::kImu);

    const std::string domain = std::to_string(kDomain);
    pid_t pid = spawn({PF_LOGGER_EXE, "--domain", domain, "--vehicle", "3", "--out", (dir / "a").string(),
                       "--mcap", (dir / "a" / "recording.mcap").string(), "--ready-topics", "pf/sim/truth",
                       "--exit-on-end", "--log-level", "warn"});
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(observer.wait_for_state(pf::msg::HEALTH_STARTING));
    // READY needs a pf/sim/truth writer: none exists yet.
    auto truth = participant.make_writer<pf::msg::SimTruthPubSubType>(pf::dds::kSimTruth);
    ASSERT_TRUE(observer.wait_for_state(pf::msg::HEALTH_READY));
    ASSERT_TRUE(truth.wait_for_matched(1, kGuard));
    ASSERT_TRUE(imu.wait_for_matched(1, kGuard));
    ASSERT_TRUE(clock.wait_for_matched(1, kGuard));

    pf::msg::SimTruth t;
    t.vehicle_id(3);
    t.position({0.1, 0.2, 1.0 / 3.0});
    ASSERT_TRUE(truth.write(t));
    pf::msg::ImuState i;
    i.vehicle_id(3);
    ASSERT_TRUE(imu.write(i));
    pf::msg::LockstepClock end;
    end.vehicle_id(3);
    end.step(0);
    end.phase(pf::msg::PHASE_END);
    ASSERT_TRUE(clock.write(end));

    const auto ack = observer.wait_for_ack();
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->vehicle_id(), 3u);
    EXPECT_EQ(ack->step(), 0u);
    EXPECT_EQ(wait_exit(pid), 0);
    const auto summary = read_json(dir / "a" / "summary.json");
    EXPECT_EQ(summary["topics"]["pf/sim/truth"]["count"], 1);
    EXPECT_EQ(summary["topics"]["pf/vehicle/imu"]["count"], 1);
    expect_clean_stop_metadata(dir / "a" / "recording.mcap", summary);
    std::ifstream csv(dir / "a" / "pf_sim_truth.csv");
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    EXPECT_EQ(row, "3,0,0,0.10000000000000001,0.20000000000000001,0.33333333333333331,0,0,0,0,0,0,0,0,0,0,0,0,0,0");

    // Without --exit-on-end it records until SIGTERM, then flushes and exits 0. Vehicle 4: the
    // clock writer's history still holds vehicle 3's END, which must not trigger a handshake here.
    observer.reset();
    pid = spawn({PF_LOGGER_EXE, "--domain", domain, "--vehicle", "4", "--out", (dir / "b").string(),
                 "--mcap", (dir / "b" / "recording.mcap").string(), "--log-level", "warn"});
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(observer.wait_for_state(pf::msg::HEALTH_READY));
    ASSERT_TRUE(truth.wait_for_matched(1, kGuard));
    t.step(7);
    ASSERT_TRUE(truth.write(t));
    // The periodic summary rewrite is the only outside view of what the process has recorded.
    const auto give_up = std::chrono::steady_clock::now() + kGuard;
    while (read_json(dir / "b" / "summary.json")["topics"]["pf/sim/truth"]["count"] != 2) {
        ASSERT_LT(std::chrono::steady_clock::now(), give_up) << "pf-logger never recorded both samples";
        std::this_thread::sleep_for(50ms);
    }
    ::kill(pid, SIGTERM);
    EXPECT_EQ(wait_exit(pid), 0);
    EXPECT_TRUE(observer.wait_for_state(pf::msg::HEALTH_STOPPING));
    const auto summary_b = read_json(dir / "b" / "summary.json");
    EXPECT_EQ(summary_b["topics"]["pf/sim/truth"]["count"], 2);
    expect_clean_stop_metadata(dir / "b" / "recording.mcap", summary_b);
    std::ifstream csv_b(dir / "b" / "pf_sim_truth.csv");
    std::vector<std::string> lines;
    for (std::string line; std::getline(csv_b, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[1].substr(0, 6), "3,0,0,");
    EXPECT_EQ(lines[2].substr(0, 6), "3,0,7,");
    std::ifstream acks_b(dir / "b" / "pf_lockstep_ack.csv");
    std::vector<std::string> ack_lines;
    for (std::string line; std::getline(acks_b, line);) ack_lines.push_back(line);
    EXPECT_EQ(ack_lines.size(), 1u) << "vehicle 3's END was answered by a vehicle-4 logger";

    fs::remove_all(dir);
}

}  // namespace

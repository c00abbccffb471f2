// pf-bench-flood: publishes what the stack publishes every control period — truth, IMU, pose,
// command, controller status — at a fixed aggregate rate for a fixed time, for tools/bench-logger
// to find the highest rate pf-logger records without loss. One participant, one writer per topic,
// the project's QoS profiles.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "dds/app.hpp"
#include "dds/topics.hpp"
#include "passiflightPubSubTypes.h"

namespace {

// The five per-period topics, each with one reusable sample whose counter fields advance.
struct StackTopics {
    explicit StackTopics(pf::dds::Participant& p)
        : truth(p.make_writer<pf::msg::SimTruthPubSubType>(pf::dds::kSimTruth)),
          imu(p.make_writer<pf::msg::ImuStatePubSubType>(pf::dds::kImu)),
          pose(p.make_writer<pf::msg::MocapPosePubSubType>(pf::dds::kMocapPose)),
          command(p.make_writer<pf::msg::ActuatorCommandPubSubType>(pf::dds::kCommand)),
          status(p.make_writer<pf::msg::ControllerStatusPubSubType>(pf::dds::kControllerStatus)) {
        truth_sample.vehicle_id(1);
        imu_sample.vehicle_id(1);
        pose_sample.vehicle_id(1);
        command_sample.vehicle_id(1);
        status_sample.vehicle_id(1);
    }
    static constexpr int kCount = 5;

    bool wait_matched(int readers, std::chrono::seconds timeout) const {
        return truth.wait_for_matched(readers, timeout) && imu.wait_for_matched(readers, timeout) &&
               pose.wait_for_matched(readers, timeout) && command.wait_for_matched(readers, timeout) &&
               status.wait_for_matched(readers, timeout);
    }
    // Sample number n goes to topic n % kCount.
    bool write(std::uint64_t n) {
        const std::uint64_t k = n / kCount;
        switch (n % kCount) {
            case 0: truth_sample.step(k); truth_sample.stamp_ns(k); return truth.write(truth_sample);
            case 1: imu_sample.seq(k); imu_sample.stamp_ns(k); return imu.write(imu_sample);
            case 2: pose_sample.frame_number(k); pose_sample.stamp_ns(k); return pose.write(pose_sample);
            case 3: command_sample.seq(k); command_sample.stamp_ns(k); return command.write(command_sample);
            default: status_sample.stamp_ns(k); return status.write(status_sample);
        }
    }
    nlohmann::json written() const {
        return {{pf::dds::kSimTruth, truth.written_count()},   {pf::dds::kImu, imu.written_count()},
                {pf::dds::kMocapPose, pose.written_count()},   {pf::dds::kCommand, command.written_count()},
                {pf::dds::kControllerStatus, status.written_count()}};
    }

    pf::dds::Writer<pf::msg::SimTruth> truth;
    pf::dds::Writer<pf::msg::ImuState> imu;
    pf::dds::Writer<pf::msg::MocapPose> pose;
    pf::dds::Writer<pf::msg::ActuatorCommand> command;
    pf::dds::Writer<pf::msg::ControllerStatus> status;
    pf::msg::SimTruth truth_sample;
    pf::msg::ImuState imu_sample;
    pf::msg::MocapPose pose_sample;
    pf::msg::ActuatorCommand command_sample;
    pf::msg::ControllerStatus status_sample;
};

}  // namespace

int main(int argc, char** argv) {
    std::uint32_t domain = 0;
    double rate_hz = 1000;
    double duration_s = 3;
    double tick_us = 250;
    int wait_readers = 1;
    CLI::App app{"pf-bench-flood: publishes pf/sim/truth, pf/vehicle/imu, pf/mocap/pose, pf/vehicle/command and "
                 "pf/controller/status in turn at an aggregate --rate for --duration; prints "
                 "{\"written\": N, \"topics\": {...}}"};
    app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232))->capture_default_str();
    app.add_option("--rate", rate_hz, "samples per second, all topics together")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--duration", duration_s, "seconds of publishing")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--tick-us", tick_us,
                   "publishing period (the paper's 4 kHz loop: 250): each tick writes the samples due by then")
        ->check(CLI::Range(10.0, 100000.0))
        ->capture_default_str();
    app.add_option("--readers", wait_readers, "readers to wait for on every topic before publishing")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    pf::dds::Participant participant(domain, "pf-bench-flood");
    StackTopics topics(participant);
    if (!topics.wait_matched(wait_readers, std::chrono::seconds(30))) {
        std::cerr << "pf-bench-flood: no reader matched every topic within 30 s on domain " << domain << '\n';
        return 1;
    }
    // Discovery of the reader's side completes a moment after the match on ours.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));

    // One sleep per tick, not per sample: at these rates per-sample timer syscalls would spend
    // the publisher's core and measure the publisher instead of the recorder.
    const auto total = static_cast<std::uint64_t>(rate_hz * duration_s);
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t refused = 0;
    std::uint64_t sent = 0;
    for (std::uint64_t tick = 1; sent < total; ++tick) {
        const double t = static_cast<double>(tick) * tick_us * 1e-6;
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                  std::chrono::duration<double>(t)));
        const auto due = std::min(total, static_cast<std::uint64_t>(rate_hz * t));
        for (; sent < due; ++sent) {
            if (!topics.write(sent)) ++refused;
        }
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    nlohmann::json written = topics.written();
    std::uint64_t total_written = 0;
    for (const auto& [topic, n] : written.items()) total_written += n.get<std::uint64_t>();
    // Participant::close() waits for the readers' acknowledgments, so the tail is repaired
    // before the writers disappear.
    participant.close();
    std::cout << nlohmann::json{{"written", total_written}, {"topics", written}, {"refused", refused},
                                {"elapsed_s", elapsed}, {"rate_hz", rate_hz}}
                     .dump()
              << std::endl;
    return 0;
}

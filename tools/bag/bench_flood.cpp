// pf-bench-flood: publishes pf/vehicle/imu samples at a fixed rate for a fixed time, for
// tools/bench-logger to find the highest rate pf-logger records without loss.
#include <chrono>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "dds/app.hpp"
#include "dds/topics.hpp"
#include "passiflightPubSubTypes.h"

int main(int argc, char** argv) {
    std::uint32_t domain = 0;
    double rate_hz = 1000;
    double duration_s = 3;
    int wait_readers = 1;
    CLI::App app{"pf-bench-flood: publishes pf/vehicle/imu at --rate for --duration, prints {\"written\": N}"};
    app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232))->capture_default_str();
    app.add_option("--rate", rate_hz, "samples per second")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--duration", duration_s, "seconds of publishing")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--readers", wait_readers, "readers to wait for before publishing")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    pf::dds::Participant participant(domain, "pf-bench-flood");
    auto writer = participant.make_writer<pf::msg::ImuStatePubSubType>(pf::dds::kImu);
    if (!writer.wait_for_matched(wait_readers, std::chrono::seconds(30))) {
        std::cerr << "pf-bench-flood: no reader matched within 30 s on domain " << domain << '\n';
        return 1;
    }
    // Discovery of the reader's side completes a moment after the match on ours.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));

    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    const auto total = static_cast<std::uint64_t>(rate_hz * duration_s);
    const auto start = std::chrono::steady_clock::now();
    pf::msg::ImuState sample;
    sample.vehicle_id(1);
    std::uint64_t refused = 0;
    for (std::uint64_t i = 0; i < total; ++i) {
        std::this_thread::sleep_until(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * static_cast<double>(i)));
        sample.seq(i);
        sample.stamp_ns(i);
        if (!writer.write(sample)) ++refused;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Lets reliable DDS repair the tail before the writer disappears.
    std::this_thread::sleep_for(std::chrono::seconds(1));
    std::cout << nlohmann::json{{"written", writer.written_count()}, {"refused", refused},
                                {"elapsed_s", elapsed}, {"rate_hz", rate_hz}}
                     .dump()
              << std::endl;
    return 0;
}

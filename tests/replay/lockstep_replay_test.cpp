// Replay closes the loop: a recorded lockstep flight fed to a fresh controller must produce the
// very same commands, byte for byte, as the controller that flew it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "csv_recording.hpp"
#include "mcap/writer.hpp"

namespace pf::replay_test {
namespace {

std::size_t csv_rows(const std::filesystem::path& csv) {
    const std::string text = read_file(csv);
    const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    return lines > 0 ? lines - 1 : 0;
}

// What the flight's own processes say they published (pf-launch's published-<node>.json) against
// what the logger holds: a replay can only reproduce a complete recording.
std::string recording_gaps(const std::filesystem::path& run_dir) {
    std::string gaps;
    const struct {
        const char* node;
        const char* topic;
        const char* csv;
    } checks[] = {{"pf-controller", "pf/vehicle/command", "pf_vehicle_command.csv"},
                  {"pf-plant", "pf/vehicle/imu", "pf_vehicle_imu.csv"},
                  {"pf-mocap", "pf/mocap/pose", "pf_mocap_pose.csv"}};
    for (const auto& c : checks) {
        const auto published_file = run_dir / (std::string("published-") + c.node + ".json");
        const auto published = nlohmann::json::parse(read_file(published_file), nullptr, false);
        if (published.is_discarded() || !published["topics"].contains(c.topic)) {
            gaps += " no count of " + std::string(c.topic) + " in " + published_file.string() + ";";
            continue;
        }
        const auto want = published["topics"][c.topic].get<std::size_t>();
        const auto have = csv_rows(run_dir / "logger" / c.csv);
        if (have != want) gaps += " " + std::string(c.topic) + " " + std::to_string(have) + "/" + std::to_string(want) + ";";
    }
    return gaps;
}

TEST(LockstepReplay, FreshControllerReproducesRecordedCommands) {
    const auto dir = fresh_dir("lockstep");
    std::filesystem::path run_dir;
    std::string gaps;
    // The recorder (pf-logger) can fall behind on a loaded 2-core machine and then says so; such a
    // flight is not a valid reference, so it is flown again (at most 3 times) instead of compared.
    for (int attempt = 1; attempt <= 3; ++attempt) {
        run_dir = dir / ("flight" + std::to_string(attempt));
        const auto flight = run({bin("pf-launch"), source("services/launch/square_lab.yaml"), "--var", "duration=3",
                                 "--domain", "147", "--root", source_root(), "--run-dir", run_dir.string()},
                                dir, std::chrono::seconds(300));
        ASSERT_EQ(flight.exit_code, 0) << "pf-launch failed:\n" << flight.err;
        gaps = recording_gaps(run_dir);
        if (gaps.empty()) break;
        std::fprintf(stderr, "note: flight %d: the logger missed samples (have/published):%s flying again\n", attempt,
                     gaps.c_str());
    }
    ASSERT_TRUE(gaps.empty()) << "every flight's recording was incomplete (pf-logger lost samples):" << gaps;
    const auto recorded_commands = run_dir / "logger" / "pf_vehicle_command.csv";
    const std::string expected = read_file(recorded_commands);
    ASSERT_GT(expected.size(), 100u);

    // A fresh controller per replay, on its own domain: nothing of the flight can leak in.
    auto replay_matches = [&](const std::filesystem::path& recording, const std::string& label) {
        SCOPED_TRACE(label);
        ChildProcess controller({bin("pf-controller"), "--clock", "lockstep", "--profile", "lab", "--domain", "148"},
                                dir / (label + "_controller.out"), dir / (label + "_controller.err"));
        const auto replayed_commands = dir / (label + "_replayed_command.csv");
        const auto replay = run({bin("pf-bag-play"), "play", recording.string(), "--lockstep-controller", "--domain",
                                 "148", "--commands-out", replayed_commands.string(), "--quiet"},
                                dir, std::chrono::seconds(300));
        ASSERT_EQ(replay.exit_code, 0) << "replay failed:\n" << replay.err;
        EXPECT_EQ(controller.wait(std::chrono::seconds(30)), 0) << read_file(dir / (label + "_controller.err"));
        const std::string actual = read_file(replayed_commands);
        EXPECT_TRUE(expected == actual) << "replayed commands differ from " << recorded_commands << " ("
                                        << actual.size() << " vs " << expected.size() << " bytes); see "
                                        << replayed_commands;
    };

    const auto recording = run_dir / "recording.mcap";
    ASSERT_TRUE(std::filesystem::exists(recording))
        << recording << " missing: pf-logger must write RUN_DIR/recording.mcap for this test";
    replay_matches(recording, "mcap");

    // The same inputs rebuilt from the logger's CSV files (independent of the MCAP recorder).
    const auto from_csv = dir / "from_csv.mcap";
    mcap_from_logger_csv(run_dir / "logger", from_csv);
    replay_matches(from_csv, "csv");

    if (!HasFailure()) std::filesystem::remove_all(dir);
}

TEST(LockstepReplay, MissingCommandsOutIsAOneLineError) {
    const auto dir = fresh_dir("lockstep_args");
    const auto recording = dir / "empty.mcap";
    {
        pf::mcap::Writer writer;
        writer.open(recording);
        writer.close();
    }
    const auto result = run({bin("pf-bag-play"), "play", recording.string(), "--lockstep-controller", "--domain", "148"},
                            dir, std::chrono::seconds(60));
    EXPECT_NE(result.exit_code, 0);
    EXPECT_NE(result.err.find("--commands-out"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace pf::replay_test

// Replay closes the loop: a recorded lockstep flight fed to a fresh controller must produce the
// very same commands, byte for byte, as the controller that flew it.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <span>

#include "child_process.hpp"
#include "csv_recording.hpp"
#include "mcap/reader.hpp"
#include "mcap/writer.hpp"
#include "passiflightPubSubTypes.h"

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
    if (have != want)
      gaps += " " + std::string(c.topic) + " " + std::to_string(have) + "/" + std::to_string(want) + ";";
  }
  return gaps;
}

// A lab square of 3 s, flown again (at most 3 times) while its recording is incomplete: the
// recorder (pf-logger) can fall behind on a loaded 2-core machine and then says so, and such a
// flight is not a valid reference. Returns its run directory.
std::filesystem::path fly_complete(const std::filesystem::path& dir, int domain,
                                   const std::vector<std::string>& vars) {
  std::filesystem::path run_dir;
  std::string gaps;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    run_dir = dir / ("flight" + std::to_string(attempt));
    std::vector<std::string> args{bin("pf-launch"), source("services/launch/square_lab.yaml"),
                                  "--var",          "duration=3",
                                  "--domain",       std::to_string(domain),
                                  "--root",         source_root(),
                                  "--run-dir",      run_dir.string()};
    for (const auto& v : vars) args.insert(args.end(), {"--var", v});
    const auto flight = run(args, dir, std::chrono::seconds(300));
    EXPECT_EQ(flight.exit_code, 0) << "pf-launch failed:\n" << flight.err;
    if (flight.exit_code != 0) return {};
    gaps = recording_gaps(run_dir);
    if (gaps.empty()) return run_dir;
    std::fprintf(stderr, "note: flight %d: the logger missed samples (have/published):%s flying again\n",
                 attempt, gaps.c_str());
  }
  ADD_FAILURE() << "every flight's recording was incomplete (pf-logger lost samples):" << gaps;
  return {};
}

// A fresh controller, on a domain of its own (not the flight's) so that nothing of the flight can leak in,
// fed `recording` by pf-bag play: its commands must be the recorded ones, byte for byte.
void expect_replay_matches(const std::filesystem::path& dir, int domain,
                           const std::filesystem::path& recording,
                           const std::filesystem::path& recorded_commands, const std::string& label) {
  SCOPED_TRACE(label);
  const std::string expected = read_file(recorded_commands);
  ASSERT_GT(expected.size(), 100u);
  ChildProcess controller(
      {bin("pf-controller"), "--clock", "lockstep", "--profile", "lab", "--domain", std::to_string(domain)},
      dir / (label + "_controller.out"), dir / (label + "_controller.err"));
  const auto replayed_commands = dir / (label + "_replayed_command.csv");
  const auto replay =
      run({bin("pf-bag-play"), "play", recording.string(), "--lockstep-controller", "--domain",
           std::to_string(domain), "--commands-out", replayed_commands.string(), "--quiet"},
          dir, std::chrono::seconds(300));
  ASSERT_EQ(replay.exit_code, 0) << "replay failed:\n" << replay.err;
  EXPECT_EQ(controller.wait(std::chrono::seconds(30)), 0) << read_file(dir / (label + "_controller.err"));
  const std::string actual = read_file(replayed_commands);
  EXPECT_TRUE(expected == actual) << "replayed commands differ from " << recorded_commands << " ("
                                  << actual.size() << " vs " << expected.size() << " bytes); see "
                                  << replayed_commands;
}

TEST(LockstepReplay, FreshControllerReproducesRecordedCommands) {
  const auto dir = fresh_dir("lockstep");
  const auto run_dir = fly_complete(dir, 147, {});
  ASSERT_FALSE(run_dir.empty());
  const auto recording = run_dir / "recording.mcap";
  ASSERT_TRUE(std::filesystem::exists(recording))
      << recording << " missing: pf-logger must write RUN_DIR/recording.mcap for this test";
  const auto recorded_commands = run_dir / "logger" / "pf_vehicle_command.csv";
  expect_replay_matches(dir, 148, recording, recorded_commands, "mcap");

  // The same inputs rebuilt from the logger's CSV files (independent of the MCAP recorder).
  const auto from_csv = dir / "from_csv.mcap";
  mcap_from_logger_csv(run_dir / "logger", from_csv);
  expect_replay_matches(dir, 148, from_csv, recorded_commands, "csv");

  if (!HasFailure()) std::filesystem::remove_all(dir);
}

// The CDR bytes of `ack` as the IDL before 14266f9 laid them out: the same members up to
// `volunteers`, without the promise's two after it.
std::vector<std::byte> ack_before_the_promise(std::span<const std::byte> cdr,
                                              const pf::msg::LockstepAck& ack) {
  std::size_t at = 0;  // past the 4-byte encapsulation header, where CDR's alignment counts from
  const auto align = [&](std::size_t size) { at = (at + size - 1) / size * size; };
  const auto string_member = [&](const std::string& text) {
    align(4);
    at += 4 + text.size() + 1;
  };
  at += 4;  // vehicle_id
  string_member(ack.node().to_string());
  align(8);
  at += 16;  // step, published_count
  string_member(ack.topic().to_string());
  align(8);
  at += 8 + 1;  // next_publish_ns, volunteers
  return {cdr.begin(), cdr.begin() + static_cast<long>(4 + at)};
}

// `in` rewritten as pf-logger wrote it before LockstepAck gained its promise: that type's schema
// is the IDL of then and its samples are laid out as then. Only for acks without a promise (the
// layout of then had none), which a flight without lookahead sends. Returns the acks rewritten.
std::size_t rewrite_as_before_the_promise(const std::filesystem::path& in, const std::filesystem::path& out) {
  std::string idl_then = read_file(source("idl/passiflight.idl"));
  for (const std::string member : {"unsigned long promised_frames;", "unsigned long long frame_period_ns;"}) {
    const auto at = idl_then.find(member);
    EXPECT_NE(at, std::string::npos) << member;
    if (at != std::string::npos) idl_then.erase(at, member.size());
  }
  pf::mcap::Reader reader;
  reader.open(in);
  pf::mcap::Writer writer;
  writer.open(out);
  std::map<std::uint16_t, std::uint16_t> schema_of, channel_of;
  std::set<std::uint16_t> ack_channels;
  for (const auto& [id, schema] : reader.summary().schemas) {
    const bool ack = schema.name == "pf::msg::LockstepAck";
    schema_of[id] = writer.add_schema(schema.name, schema.encoding, ack ? idl_then : schema.data);
  }
  for (const auto& [id, channel] : reader.summary().channels) {
    channel_of[id] = writer.add_channel(schema_of.at(channel.schema_id), channel.topic,
                                        channel.message_encoding, channel.metadata);
    if (channel.topic == "pf/lockstep/ack") ack_channels.insert(id);
  }
  std::size_t rewritten = 0;
  reader.for_each_message([&](const pf::mcap::MessageView& m) {
    if (!ack_channels.count(m.channel_id)) {
      writer.write(channel_of.at(m.channel_id), m.sequence, m.log_time, m.publish_time, m.data.data(),
                   m.data.size());
      return;
    }
    pf::msg::LockstepAckPubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(m.data.size()));
    std::memcpy(payload.data, m.data.data(), m.data.size());
    payload.length = static_cast<std::uint32_t>(m.data.size());
    pf::msg::LockstepAck ack;
    ASSERT_TRUE(type.deserialize(&payload, &ack));
    ASSERT_EQ(ack.promised_frames(), 0u) << "an ack with a promise has no layout of then";
    const auto then = ack_before_the_promise(m.data, ack);
    ASSERT_LT(then.size(), m.data.size());
    writer.write(channel_of.at(m.channel_id), m.sequence, m.log_time, m.publish_time, then.data(),
                 then.size());
    ++rewritten;
  });
  writer.close();
  return rewritten;
}

// A recording made before LockstepAck had its promise (14266f9) still replays: its acks decode
// with no promise, which is what they meant, and the controller answers as it did.
TEST(LockstepReplay, ARecordingMadeBeforeTheAckHadItsPromiseReplaysAlike) {
  const auto dir = fresh_dir("lockstep_before_promise");
  const auto run_dir = fly_complete(dir, 164, {"lookahead=off"});
  ASSERT_FALSE(run_dir.empty());
  const auto then = dir / "before_the_promise.mcap";
  EXPECT_GT(rewrite_as_before_the_promise(run_dir / "recording.mcap", then), 100u);
  ASSERT_FALSE(HasFailure());
  expect_replay_matches(dir, 165, then, run_dir / "logger" / "pf_vehicle_command.csv", "before_the_promise");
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
  const auto result =
      run({bin("pf-bag-play"), "play", recording.string(), "--lockstep-controller", "--domain", "148"}, dir,
          std::chrono::seconds(60));
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("--commands-out"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace pf::replay_test

// The MCAP recording end to end: an independent reader agrees with the CSV files, nothing any
// process published is missing, damaged files never crash pf-bag, a killed logger's file is
// salvaged and recovered.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "csv_table.hpp"
#include "dds/topics.hpp"
#include "mcap/writer.hpp"
#include "stack_harness.hpp"

extern char** environ;

namespace pf::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string csv_name(std::string topic) {
  for (char& c : topic) c = c == '/' ? '_' : c;
  return topic + ".csv";
}

// A short lockstep lab flight recorded to DIR/recording.mcap (and CSV in DIR/logger).
fs::path record_lab_flight(const std::string& name, int domain, const std::string& duration) {
  const fs::path dir = fresh_dir(name);
  const auto result =
      launch(source("services/launch/square_lab.yaml"), dir, domain, {"duration=" + duration});
  EXPECT_EQ(result.exit_code, 0) << "pf-launch failed; logs in " << dir;
  EXPECT_TRUE(fs::exists(dir / "recording.mcap")) << dir;
  return dir;
}

json bag_info_json(const fs::path& file, int* exit_code = nullptr, const std::string& err = "") {
  const auto r = run(quote(bin("pf-bag")) + " info --json " + quote(file.string()), err);
  if (exit_code != nullptr) *exit_code = r.exit_code;
  if (r.exit_code != 0) return json();
  return last_json_line(r.out);
}

// The CSV text the logger writes for one decoded field value (see services/logger/csv_format.hpp).
bool same_value(const std::string& csv, const json& decoded) {
  if (decoded.is_boolean()) return csv == (decoded.get<bool>() ? "1" : "0");
  if (decoded.is_string()) return csv == decoded.get<std::string>();
  if (decoded.is_number_integer() || decoded.is_number_unsigned()) return csv == decoded.dump();
  if (decoded.is_number_float()) return std::strtod(csv.c_str(), nullptr) == decoded.get<double>();
  return false;
}

std::string sequence_text(const json& values) {
  std::string text;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) text += ';';
    const auto& v = values[i];
    text += v.is_boolean() ? (v.get<bool>() ? "1" : "0") : v.is_string() ? v.get<std::string>() : v.dump();
  }
  return text;
}

// Column name -> expected CSV text check, from a decoded message and the CSV header.
void expect_row_matches(const std::string& topic, const CsvTable& table, const json& decoded) {
  ASSERT_FALSE(table.rows.empty()) << topic;
  const auto& row = table.rows.front();
  ASSERT_EQ(row.size(), table.header.size()) << topic;
  std::map<std::string, std::string> csv;
  for (std::size_t i = 0; i < row.size(); ++i) csv[table.header[i]] = row[i];
  std::size_t compared = 0;
  for (const auto& [field, value] : decoded.items()) {
    if (value.is_array() && csv.count(field) == 0) {
      const char* const* axes = nullptr;
      static const char* const xyz[] = {"x", "y", "z"};
      static const char* const wxyz[] = {"w", "x", "y", "z"};
      ASSERT_TRUE(value.size() == 3 || value.size() == 4) << topic << "." << field;
      axes = value.size() == 3 ? xyz : wxyz;
      for (std::size_t k = 0; k < value.size(); ++k) {
        const std::string column = field + "_" + axes[k];
        ASSERT_EQ(csv.count(column), 1u) << topic << ": no CSV column " << column;
        EXPECT_TRUE(same_value(csv[column], value[k]))
            << topic << "." << column << ": CSV " << csv[column] << " vs decoded " << value[k].dump();
        ++compared;
      }
    } else if (value.is_array()) {
      EXPECT_EQ(csv[field], sequence_text(value)) << topic << "." << field;
      ++compared;
    } else {
      ASSERT_EQ(csv.count(field), 1u) << topic << ": no CSV column " << field;
      EXPECT_TRUE(same_value(csv[field], value))
          << topic << "." << field << ": CSV " << csv[field] << " vs decoded " << value.dump();
      ++compared;
    }
  }
  EXPECT_EQ(compared, table.header.size()) << topic << ": decoded fields do not cover the CSV columns";
}

TEST(Recording, IndependentReaderAgreesWithCsv) {
  const fs::path dir = record_lab_flight("independent", 140, "2");
  const std::string deps = PF_RECORDING_NODE_DEPS;
  const auto install =
      run("bash " + quote(source("tests/recording/node_deps.sh")) + " " + quote(deps) + " 2>&1");
  ASSERT_EQ(install.exit_code, 0) << "npm install of @mcap/core / @foxglove/omgidl-* into " << deps
                                  << " failed, so the independent reader cannot run:\n"
                                  << install.out;
  const auto read = run("node " + quote(source("tests/recording/read_recording.cjs")) + " " + quote(deps) +
                            " " + quote((dir / "recording.mcap").string()),
                        (dir / "node.err").string());
  ASSERT_EQ(read.exit_code, 0) << read_file(dir / "node.err");
  const json result = last_json_line(read.out);

  const json logger_summary = json::parse(read_file(dir / "logger" / "summary.json"));
  std::size_t topics_checked = 0;
  for (const auto& [topic, count] : result["counts"].items()) {
    ASSERT_TRUE(logger_summary["topics"].contains(topic)) << topic;
    const CsvTable table = read_csv(dir / "logger" / csv_name(topic));
    EXPECT_EQ(count.get<std::size_t>(), table.rows.size()) << topic << ": recording vs CSV rows";
    if (count.get<std::size_t>() == 0) continue;
    ASSERT_TRUE(result["first"].contains(topic)) << topic;
    expect_row_matches(topic, table, result["first"][topic]);
    ++topics_checked;
  }
  // Every flight topic (truth, imu, command, status, mocap, set-point, clock, health, ack).
  EXPECT_GE(topics_checked, 9u) << result.dump();
  EXPECT_EQ(result["schemas"]["pf/sim/truth"], "pf::msg::SimTruth");
}

std::map<std::string, std::uint64_t> published_counts(const fs::path& dir, std::vector<std::string>& nodes) {
  std::map<std::string, std::uint64_t> sums;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("published-", 0) != 0 || entry.path().extension() != ".json") continue;
    const json j = json::parse(read_file(entry.path()));
    nodes.push_back(j["node"].get<std::string>());
    for (const auto& [topic, n] : j["topics"].items()) sums[topic] += n.get<std::uint64_t>();
  }
  return sums;
}

TEST(Recording, NothingLostAt1kHz) {
  const fs::path dir = fresh_dir("nothing-lost");
  const auto result = launch(source("tests/recording/square_lab_1khz.yaml"), dir, 141, {"duration=60"});
  ASSERT_EQ(result.exit_code, 0) << "pf-launch failed; logs in " << dir;
  const json info = bag_info_json(dir / "recording.mcap");
  ASSERT_TRUE(info.is_object()) << "pf-bag info failed on " << dir / "recording.mcap";
  ASSERT_FALSE(info["salvaged"].get<bool>());
  std::vector<std::string> nodes;
  const auto published = published_counts(dir, nodes);
  for (const char* node : {"pf-plant", "pf-mocap", "pf-setpoint", "pf-controller"}) {
    EXPECT_NE(std::find(nodes.begin(), nodes.end(), node), nodes.end())
        << "no published-" << node << ".json in " << dir;
  }
  // 60 s at 1 kHz: the plant's IMU alone is 60 001 samples.
  EXPECT_GE(published.at("pf/vehicle/imu"), 60'000u);
  auto recorded = [&](const std::string& topic) -> std::uint64_t {
    return info["topics"].contains(topic) ? info["topics"][topic]["count"].get<std::uint64_t>() : 0;
  };
  // The END clock sample carries how many poses the run consists of. pf-mocap publishes one more
  // pose (the one at the final step) and exits at once on END, so that last one can miss the
  // logger; it lies outside the run the plant ends.
  const auto exported = run(quote(bin("pf-bag")) + " export " + quote((dir / "recording.mcap").string()) +
                            " --csv " + quote((dir / "exported").string()));
  ASSERT_EQ(exported.exit_code, 0);
  const CsvTable clock = read_csv(dir / "exported" / csv_name("pf/lockstep/clock"));
  ASSERT_FALSE(clock.rows.empty());
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(clock.header.begin(), clock.header.end(), name) -
                                    clock.header.begin());
  };
  ASSERT_EQ(clock.rows.back()[column("phase")], "2") << "last clock sample is not END";
  // The END's count of poses: the sum over its sensors that publish pf/mocap/pose.
  const auto split = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ';');) out.push_back(item);
    return out;
  };
  const auto topics = split(clock.rows.back()[column("sensor_topics")]);
  const auto counts = split(clock.rows.back()[column("published")]);
  ASSERT_EQ(topics.size(), counts.size());
  std::uint64_t run_poses = 0;
  for (std::size_t i = 0; i < topics.size(); ++i)
    if (topics[i] == "pf/mocap/pose") run_poses += std::stoull(counts[i]);
  ASSERT_GT(run_poses, 0u) << "the END clock counts no poses";
  for (const auto& [topic, n] : published) {
    if (topic == "pf/mocap/pose") {
      EXPECT_GE(recorded(topic), run_poses) << topic;
      EXPECT_LE(recorded(topic), n) << topic;
      EXPECT_LE(n - run_poses, 1u) << topic << ": more than the final pose beyond the END count";
    } else if (topic == "pf/lockstep/truth") {
      // The plant's copy of the truth at the steps a sensor answers, for that sensor: not
      // recorded, and never more than the truth itself.
      EXPECT_LE(n, published.at("pf/sim/truth")) << topic;
    } else if (topic == "pf/health") {
      // Each node's STOPPING report is sent while the stack shuts down, possibly after the
      // logger closed; every other health sample must be there.
      EXPECT_LE(recorded(topic), n) << topic;
      EXPECT_GE(recorded(topic) + nodes.size(), n) << topic;
    } else {
      EXPECT_EQ(recorded(topic), n) << topic << ": recorded vs published (sum of published-*.json in " << dir
                                    << ")";
    }
  }
}

TEST(Recording, DamagedFilesNeverCrashPfBag) {
  const fs::path dir = record_lab_flight("damaged", 142, "1");
  const std::string original = read_file(dir / "recording.mcap");
  ASSERT_GT(original.size(), 1000u);
  const fs::path work = dir / "damaged";
  fs::create_directories(work);
  int corrupted_errors = 0;
  auto check = [&](const std::string& bytes, const std::string& what) {
    const fs::path file = work / "case.mcap";
    const fs::path err = work / "case.err";
    {
      std::ofstream(file, std::ios::binary | std::ios::trunc)
          .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    // A guard rather than a timing assertion: a hang shows up as exit 124, not as a slow test.
    const auto r = run("timeout 60 " + quote(bin("pf-bag")) + " info " + quote(file.string()) + " >/dev/null",
                       err.string());
    const std::string stderr_text = read_file(err);
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << what << ": exit " << r.exit_code << "\n"
                                                      << stderr_text;
    if (r.exit_code == 1) {
      ++corrupted_errors;
      const auto first_newline = stderr_text.find('\n');
      EXPECT_EQ(first_newline, stderr_text.size() - 1) << what << ": not one line:\n" << stderr_text;
      EXPECT_NE(stderr_text.find("offset"), std::string::npos)
          << what << ": no offset named: " << stderr_text;
    }
  };
  constexpr int kCases = 60;
  for (int i = 0; i < kCases; ++i) {
    const std::size_t length = (original.size() - 1) * static_cast<std::size_t>(i) / kCases;
    check(original.substr(0, length), "truncated to " + std::to_string(length));
  }
  for (int i = 0; i < kCases; ++i) {
    std::string flipped = original;
    const std::size_t at =
        (original.size() - 1) * static_cast<std::size_t>(i) / kCases + static_cast<std::size_t>(i % 7);
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << (i % 8)));
    check(flipped, "bit " + std::to_string(i % 8) + " flipped at offset " + std::to_string(at));
  }
  // Flips inside CRC-covered chunks must be caught, so some cases are errors.
  EXPECT_GT(corrupted_errors, 0);
}

// A lockstep recording made before LockstepAck gained its promise fields does not decode as
// today's type; pf-bag says that the recording's IDL is another version's, which it can tell
// from the schema the recording carries, and says nothing of the kind where the IDL is this one.
TEST(Recording, ExportOfAnOlderTypeSaysTheRecordingsIdlDiffers) {
  const fs::path dir = fresh_dir("older-idl");
  auto export_with_idl = [&](const std::string& idl, const std::string& name) {
    const fs::path file = dir / (name + ".mcap");
    {
      pf::mcap::Writer writer;
      writer.open(file);
      const auto schema = writer.add_schema("pf::msg::LockstepAck", "omgidl", idl);
      const auto channel = writer.add_channel(schema, "pf/lockstep/ack", "cdr");
      // CDR header and a vehicle_id, then nothing: the fields every version has are not there.
      const std::byte bytes[] = {std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0},
                                 std::byte{1}, std::byte{0}, std::byte{0}, std::byte{0}};
      writer.write(channel, 0, 1, 1, bytes, sizeof bytes);
      writer.close();
    }
    const fs::path err = dir / (name + ".err");
    const auto r = run(
        quote(bin("pf-bag")) + " export " + quote(file.string()) + " --csv " + quote((dir / name).string()),
        err.string());
    EXPECT_EQ(r.exit_code, 1) << name;
    return read_file(err);
  };
  // Refused before any byte is decoded: bytes of a changed type may decode and mean something else.
  const std::string older =
      export_with_idl("module pf { module msg { struct LockstepAck { long x; }; }; };", "older");
  EXPECT_NE(older.find("not exporting channel 1 (pf/lockstep/ack): the recording was made with an IDL other "
                       "than this build's, in which pf::msg::LockstepAck differs"),
            std::string::npos)
      << older;
  EXPECT_NE(older.find("not exported, recorded with another IDL: pf/lockstep/ack"), std::string::npos)
      << older;
  EXPECT_FALSE(fs::exists(dir / "older" / "pf_lockstep_ack.csv"));
  EXPECT_EQ(bag_info_json(dir / "older.mcap")["topics"]["pf/lockstep/ack"]["idl"], "differs");
  const std::string same = export_with_idl(read_file(source("idl/passiflight.idl")), "same");
  EXPECT_NE(same.find("cannot decode message 0 of pf/lockstep/ack"), std::string::npos) << same;
  EXPECT_EQ(same.find("an IDL other than this build's"), std::string::npos) << same;
  EXPECT_EQ(bag_info_json(dir / "same.mcap")["topics"]["pf/lockstep/ack"]["idl"], "same");
}

// A LockstepAck recorded before it had its promise (14266f9): the bytes the IDL of then gave, in
// little-endian CDR, and that IDL as the schema. It exports, with the promise's members 0: no promise.
TEST(Recording, ExportOfATypeThatOnlyGainedMembersSinceReadsThemAsZero) {
  const fs::path dir = fresh_dir("appended-idl");
  std::vector<std::byte> cdr;
  auto put = [&](std::uint64_t value, std::size_t size) {
    while ((cdr.size() - 4) % size != 0) cdr.push_back(std::byte{0});  // CDR aligns to the size
    for (std::size_t i = 0; i < size; ++i) cdr.push_back(static_cast<std::byte>((value >> (8 * i)) & 0xFF));
  };
  auto put_string = [&](const std::string& text) {
    put(text.size() + 1, 4);
    for (char c : text) cdr.push_back(static_cast<std::byte>(c));
    cdr.push_back(std::byte{0});
  };
  cdr = {std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0}};  // CDR_LE
  put(3, 4);                                                       // vehicle_id
  put_string("mocap");                                             // node
  put(500, 8);                                                     // step
  put(101, 8);                                                     // published_count
  put_string("pf/mocap/pose");                                     // topic
  put(1'010'000'000, 8);                                           // next_publish_ns
  put(1, 1);                                                       // volunteers
  std::string idl_then = read_file(source("idl/passiflight.idl"));
  for (const std::string member : {"unsigned long promised_frames;", "unsigned long long frame_period_ns;"}) {
    const auto at = idl_then.find(member);
    ASSERT_NE(at, std::string::npos) << member;
    idl_then.erase(at, member.size());
  }
  const fs::path file = dir / "then.mcap";
  {
    pf::mcap::Writer writer;
    writer.open(file);
    const auto schema = writer.add_schema("pf::msg::LockstepAck", "omgidl", idl_then);
    const auto channel = writer.add_channel(schema, "pf/lockstep/ack", "cdr");
    writer.write(channel, 0, 1, 1, cdr.data(), cdr.size());
    writer.close();
  }
  const fs::path err = dir / "export.err";
  const auto r = run(quote(bin("pf-bag")) + " export " + quote(file.string()) + " --csv " +
                         quote((dir / "exported").string()),
                     err.string());
  const std::string said = read_file(err);
  ASSERT_EQ(r.exit_code, 0) << said;
  EXPECT_NE(said.find("note: pf/lockstep/ack was recorded before pf::msg::LockstepAck had promised_frames, "
                      "frame_period_ns"),
            std::string::npos)
      << said;
  const CsvTable acks = read_csv(dir / "exported" / csv_name("pf/lockstep/ack"));
  ASSERT_EQ(acks.rows.size(), 1u);
  const auto value = [&](const std::string& name) {
    const auto at = std::find(acks.header.begin(), acks.header.end(), name);
    EXPECT_NE(at, acks.header.end()) << name;
    return at == acks.header.end() ? "" : acks.rows[0][static_cast<std::size_t>(at - acks.header.begin())];
  };
  EXPECT_EQ(value("vehicle_id"), "3");
  EXPECT_EQ(value("node"), "mocap");
  EXPECT_EQ(value("step"), "500");
  EXPECT_EQ(value("published_count"), "101");
  EXPECT_EQ(value("topic"), "pf/mocap/pose");
  EXPECT_EQ(value("next_publish_ns"), "1010000000");
  EXPECT_EQ(value("volunteers"), "1");
  EXPECT_EQ(value("promised_frames"), "0");
  EXPECT_EQ(value("frame_period_ns"), "0");
  // pf-bag info says what this build reads differently.
  const json info = bag_info_json(file);
  EXPECT_EQ(info["topics"]["pf/lockstep/ack"]["idl"], "appended: promised_frames, frame_period_ns")
      << info.dump();
  const auto text = run(quote(bin("pf-bag")) + " info " + quote(file.string()));
  EXPECT_NE(
      text.out.find("idl:         recorded with an IDL other than this build's\n  pf/lockstep/ack: "
                    "pf::msg::LockstepAck has gained promised_frames, frame_period_ns since; read as 0\n"),
      std::string::npos)
      << text.out;
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

TEST(Recording, KilledLoggerIsSalvagedAndRecovered) {
  const fs::path dir = fresh_dir("killed");
  const fs::path recording = dir / "killed.mcap";
  const pid_t logger =
      spawn({bin("pf-logger"), "--domain", "143", "--clock", "realtime", "--format", "mcap", "--mcap",
             recording.string(), "--out", (dir / "logger").string(), "--chunk-size", "4096"},
            dir / "logger.log");
  ASSERT_GT(logger, 0);
  std::atomic<bool> flight_done{false};
  CommandResult flight;
  std::thread flying([&] {
    flight = launch(source("tests/recording/hover_without_logger.yaml"), dir / "run", 143, {"duration=8"});
    flight_done = true;
  });
  // Kill once several chunks are on disk (or the flight ended): a state, not a time. The file
  // starts with one schema per topic, each the whole IDL text.
  const auto data_start = std::size(pf::dds::kAllTopics) * fs::file_size(source("idl/passiflight.idl"));
  std::error_code error;
  while (!flight_done && (fs::file_size(recording, error) < data_start + 40'000 || error)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(::kill(logger, SIGKILL), 0);
  int status = 0;
  ::waitpid(logger, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << read_file(dir / "logger.log");
  flying.join();

  int exit_code = -1;
  const json salvaged = bag_info_json(recording, &exit_code, (dir / "info.err").string());
  ASSERT_EQ(exit_code, 0) << read_file(dir / "info.err");
  EXPECT_NE(read_file(dir / "info.err").find("warning"), std::string::npos) << read_file(dir / "info.err");
  ASSERT_TRUE(salvaged["salvaged"].get<bool>()) << salvaged.dump();
  const auto salvaged_messages = salvaged["salvage"]["messages"].get<std::uint64_t>();
  EXPECT_GT(salvaged["salvage"]["chunks"].get<std::uint64_t>(), 0u) << salvaged.dump();
  EXPECT_GT(salvaged_messages, 0u);

  const fs::path recovered = dir / "recovered.mcap";
  const auto r =
      run(quote(bin("pf-bag")) + " recover " + quote(recording.string()) + " " + quote(recovered.string()),
          (dir / "recover.err").string());
  ASSERT_EQ(r.exit_code, 0) << read_file(dir / "recover.err");
  const json clean = bag_info_json(recovered, &exit_code, (dir / "clean.err").string());
  ASSERT_EQ(exit_code, 0) << read_file(dir / "clean.err");
  EXPECT_FALSE(clean["salvaged"].get<bool>());
  EXPECT_EQ(read_file(dir / "clean.err"), "");
  EXPECT_GE(clean["messages"].get<std::uint64_t>(), salvaged_messages);
  EXPECT_GE(clean["topics"]["pf/vehicle/imu"]["count"].get<std::uint64_t>(), 1u) << clean.dump();
}

}  // namespace
}  // namespace pf::test

// DDS-Security (tools/security, --security / PF_DDS_SECURITY), multi-process and asserted on what
// the vehicle received and what the secure recorder wrote: the realtime hover flies with every
// service authenticated and encrypted; a participant without credentials on the same host (this
// test process) hears nothing and its KILL reaches nobody; a valid identity without permission to
// publish pf/vehicle/control cannot arm or kill; broken security files are refused at start with
// one line naming the file and the reason; pf-topic and pf-bag play work on a secure domain when
// given the PKI, and only within their identities' permissions.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <thread>

#include "csv_table.hpp"
#include "dds/participant.hpp"
#include "dds/topics.hpp"
#include "launcher_arm_rows.hpp"
#include "passiflightPubSubTypes.h"
#include "realtime_stack.hpp"
#include "test_files.hpp"

namespace pf::test {
namespace {

using namespace rt;
constexpr int kDomain = 229;
constexpr int kRefusalDomain = 230;  // also the operator tools' test: no vehicle on it

std::string sh(const std::string& script, const std::filesystem::path& dir, const std::string& label) {
  const int rc =
      run_program({"/bin/bash", "-c", script}, dir / (label + ".out"), dir / (label + ".err"), Seconds(60.0));
  EXPECT_EQ(rc, 0) << label << ": " << read_file(dir / (label + ".err"));
  return read_file(dir / (label + ".out"));
}

// pf-vehicle-ctl with the given environment (VAR=value...), its exit code; output in DIR/LABEL.*.
int vehicle_ctl(const std::vector<std::string>& env, const std::vector<std::string>& args,
                const std::filesystem::path& dir, const std::string& label) {
  std::vector<std::string> argv = {"/usr/bin/env"};
  argv.insert(argv.end(), env.begin(), env.end());
  argv.push_back(bin("pf-vehicle-ctl"));
  argv.insert(argv.end(), args.begin(), args.end());
  return run_program(argv, dir / (label + ".out"), dir / (label + ".err"), Seconds(60.0));
}

std::string one_line(const std::string& text) {
  std::string out;
  for (std::size_t a = 0; a < text.size();) {
    const auto b = text.find('\n', a);
    const std::string line = text.substr(a, b == std::string::npos ? std::string::npos : b - a);
    if (line.find("error:") != std::string::npos) out += line + "\n";
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

TEST(Security, SecureHoverIgnoresRoguesAndCommandersWithoutPermission) {
  const auto dir = fresh_dir("security-hover");
  const auto sec = dir / "sec";
  sh(source("tools/security") + " init " + sec.string(), dir, "init");
  const std::string secure = "PF_DDS_SECURITY=" + sec.string();
  const std::string domain = std::to_string(kDomain);

  Process launch;
  ASSERT_TRUE(launch.spawn(
      {"/usr/bin/env", secure, bin("pf-launch"), source("services/launch/realtime_hover.yaml"), "--root",
       source_root(), "--domain", domain, "--run-dir", (dir / "run").string(), "--var", "duration=20"},
      dir / "launch.out"));
  const auto deadline = Clock::now() + Seconds(60.0);
  while (read_file(dir / "run" / "launch.log").find("arm: vehicle armed") == std::string::npos &&
         Clock::now() < deadline && launch.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_NE(read_file(dir / "run" / "launch.log").find("arm: vehicle armed"), std::string::npos)
      << "the secure stack never armed:\n"
      << read_file(dir / "launch.out") << read_file(dir / "run" / "arm.log");

  // A rogue without credentials on the same host: this process, unsecured, listening.
  std::atomic<uint64_t> rogue_heard{0};
  {
    pf::dds::Participant rogue(kDomain, "pf-rogue");
    auto truth = rogue.make_reader<pf::msg::SimTruthPubSubType>(
        pf::dds::kSimTruth, [&](const pf::msg::SimTruth&) { ++rogue_heard; }, pf::dds::QosSet::Realtime);
    auto status = rogue.make_reader<pf::msg::VehicleStatusPubSubType>(
        pf::dds::kVehicleStatus, [&](const pf::msg::VehicleStatus&) { ++rogue_heard; },
        pf::dds::QosSet::Realtime);
    // Its KILL: pf-vehicle-ctl without credentials sends it even when no vehicle answers.
    const int rogue_kill = vehicle_ctl({}, {"kill", "--timeout", "3", "--domain", domain}, dir, "rogue-kill");
    EXPECT_NE(rogue_kill, 0) << "a KILL without credentials was confirmed:\n"
                             << read_file(dir / "rogue-kill.out");
  }
  EXPECT_EQ(rogue_heard.load(), 0u)
      << "samples of the secure domain reached a participant without credentials";

  // A valid identity without permission to publish pf/vehicle/control (pf-topic's).
  const int unpermitted =
      vehicle_ctl({secure, "PF_DDS_IDENTITY=pf-topic"}, {"kill", "--timeout", "3", "--domain", domain}, dir,
                  "unpermitted-kill");
  EXPECT_NE(unpermitted, 0) << read_file(dir / "unpermitted-kill.out");
  EXPECT_NE(
      read_file(dir / "unpermitted-kill.err")
          .find("pf/vehicle/control: the DDS-Security permissions of 'pf-topic' do not allow publishing it"),
      std::string::npos)
      << read_file(dir / "unpermitted-kill.err");
  // And the one that may: status answers (proof the secure domain was reachable at all).
  const int allowed = vehicle_ctl({secure}, {"status", "--timeout", "10", "--domain", domain}, dir, "status");
  EXPECT_EQ(allowed, 0) << read_file(dir / "status.out") << read_file(dir / "status.err");
  EXPECT_NE(read_file(dir / "status.out").find("armed"), std::string::npos) << read_file(dir / "status.out");

  const auto st = launch.wait(Seconds(90.0));
  ASSERT_TRUE(exited_zero(st)) << (st ? describe_status(*st) : "still running") << "\n"
                               << read_file(dir / "launch.out");

  // The secure recorder's view: the vehicle was never killed, and no control came from a rogue.
  const auto status_csv =
      pf::report::CsvTable::load((dir / "run" / "logger" / "pf_vehicle_status.csv").string());
  const auto arming = status_csv.column("arming"), sender = status_csv.column("last_control_sender");
  ASSERT_GT(status_csv.rows(), 50u);
  for (std::size_t i = 0; i < status_csv.rows(); ++i) {
    ASSERT_NE(status_csv.integer(i, arming), pf::msg::ARMING_KILLED) << "row " << i;
    ASSERT_EQ(status_csv.text(i, sender).find("vehicle-ctl"), std::string::npos)
        << "row " << i << ": a control from " << status_csv.text(i, sender);
  }
  expect_only_the_launchers_arm(
      pf::report::CsvTable::load((dir / "run" / "logger" / "pf_vehicle_control.csv").string()));
  const auto truth = pf::report::CsvTable::load((dir / "run" / "logger" / "pf_sim_truth.csv").string());
  ASSERT_GT(truth.rows(), 1000u);
  EXPECT_NEAR(truth.number(truth.rows() - 1, truth.column("position_z")), 1.0, 0.1)
      << "not hovering at the end";
}

TEST(Security, BrokenFilesAreRefusedAtStartNamingTheFileAndTheReason) {
  const auto dir = fresh_dir("security-refusals");
  const auto sec = dir / "sec", other = dir / "other";
  sh(source("tools/security") + " init " + sec.string() + " --identities 'pf-vehicle-ctl pf-topic'", dir,
     "init");
  sh(source("tools/security") + " init " + other.string() + " --identities pf-vehicle-ctl", dir,
     "init-other");
  const auto id = sec / "identities" / "pf-vehicle-ctl";
  const auto status = [&](const std::string& label) {
    const int rc =
        vehicle_ctl({"PF_DDS_SECURITY=" + sec.string()},
                    {"status", "--timeout", "1", "--domain", std::to_string(kRefusalDomain)}, dir, label);
    return std::make_pair(rc, one_line(read_file(dir / (label + ".err"))));
  };
  const auto keep = [&](const std::filesystem::path& f) {
    std::filesystem::copy_file(f, dir / f.filename(), std::filesystem::copy_options::overwrite_existing);
  };
  const auto restore = [&](const std::filesystem::path& f) {
    std::filesystem::copy_file(dir / f.filename(), f, std::filesystem::copy_options::overwrite_existing);
  };

  {  // untouched: the participant starts (no vehicle on this domain, so status says so)
    const auto [rc, line] = status("ok");
    EXPECT_EQ(line, "") << read_file(dir / "ok.err");
  }
  {  // a tampered permissions file
    keep(id / "permissions.p7s");
    std::string text = read_file(id / "permissions.p7s");
    const auto at = text.find("pf/vehicle/control");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 18, "pf/vehicle/command");
    write_file(id / "permissions.p7s", text);
    const auto [rc, line] = status("tampered");
    EXPECT_EQ(rc, 1);
    EXPECT_NE(line.find((id / "permissions.p7s").string() + ": bad signature"), std::string::npos) << line;
    restore(id / "permissions.p7s");
  }
  {  // a certificate from another CA
    keep(id / "cert.pem");
    std::filesystem::copy_file(other / "identities" / "pf-vehicle-ctl" / "cert.pem", id / "cert.pem",
                               std::filesystem::copy_options::overwrite_existing);
    const auto [rc, line] = status("other-ca");
    EXPECT_EQ(rc, 1);
    EXPECT_NE(line.find((id / "cert.pem").string() + ": certificate signature failure"), std::string::npos)
        << line;
    restore(id / "cert.pem");
  }
  {  // an expired certificate, issued by the lab's own CA for 2020-01-01 only
    keep(id / "cert.pem");
    const auto db = dir / "ca-db";
    std::filesystem::create_directories(db);
    write_file(db / "index.txt", "");
    write_file(db / "serial", "01\n");
    write_file(dir / "ca.cnf", "[ca]\ndefault_ca = lab\n[lab]\ndatabase = " + (db / "index.txt").string() +
                                   "\nnew_certs_dir = " + db.string() +
                                   "\nserial = " + (db / "serial").string() +
                                   "\ndefault_md = sha256\npolicy = any\n[any]\ncommonName = supplied\n");
    sh("openssl req -new -key " + (id / "key.pem").string() +
           " -subj '/C=XX/O=passiflight lab/CN=pf-vehicle-ctl' -out " + (dir / "x.csr").string() +
           " && openssl ca -batch -notext -config " + (dir / "ca.cnf").string() + " -cert " +
           (sec / "ca.pem").string() + " -keyfile " + (sec / "ca.key").string() + " -in " +
           (dir / "x.csr").string() + " -out " + (id / "cert.pem").string() +
           " -startdate 20200101000000Z -enddate 20200102000000Z",
       dir, "expired-cert");
    const auto [rc, line] = status("expired");
    EXPECT_EQ(rc, 1);
    EXPECT_NE(line.find((id / "cert.pem").string() + ": certificate has expired"), std::string::npos) << line;
    restore(id / "cert.pem");
  }
  {  // another identity's permissions: its subject is not this certificate's
    keep(id / "permissions.p7s");
    std::filesystem::copy_file(sec / "identities" / "pf-topic" / "permissions.p7s", id / "permissions.p7s",
                               std::filesystem::copy_options::overwrite_existing);
    const auto [rc, line] = status("subject");
    EXPECT_EQ(rc, 1);
    EXPECT_NE(line.find("subject 'CN=pf-vehicle-ctl,O=passiflight lab,C=XX'"), std::string::npos) << line;
    EXPECT_NE(line.find("is not in the permissions"), std::string::npos) << line;
    restore(id / "permissions.p7s");
  }
  {  // a missing identity
    const int rc =
        vehicle_ctl({"PF_DDS_SECURITY=" + sec.string(), "PF_DDS_IDENTITY=pf-nobody"},
                    {"status", "--timeout", "1", "--domain", std::to_string(kRefusalDomain)}, dir, "missing");
    EXPECT_EQ(rc, 1);
    EXPECT_NE(one_line(read_file(dir / "missing.err")).find("identities/pf-nobody/cert.pem: no such file"),
              std::string::npos)
        << read_file(dir / "missing.err");
  }
}

// A recording replayed onto a secure domain (pf-bag play --security, its own identity) reaches a
// secure pf-topic and no participant without credentials; what pf-bag-play's permissions leave out
// (commands) is refused naming the topic; an identity the PKI lacks is refused at start.
TEST(Security, TopicAndBagPlayWorkOnASecureDomainWithinTheirPermissions) {
  const auto dir = fresh_dir("security-tools");
  const auto sec = dir / "sec", recording = dir / "synthetic.mcap";
  sh(source("tools/security") + " init " + sec.string() + " --identities 'pf-topic pf-bag-play'", dir,
     "init");
  sh(bin("pf-bag-bench-synth") + " " + recording.string() + " --seconds 3", dir, "synth");
  const std::string domain = std::to_string(kRefusalDomain);

  Process secure_echo, plain_echo;
  ASSERT_TRUE(secure_echo.spawn({bin("pf-topic"), "echo", "pf/sim/truth", "--count", "20", "--csv",
                                 "--domain", domain, "--security", sec.string()},
                                dir / "secure-echo.out"));
  ASSERT_TRUE(plain_echo.spawn({bin("pf-topic"), "echo", "pf/sim/truth", "--count", "1", "--domain", domain},
                               dir / "plain-echo.out"));
  // Waits for one reader (the secure echo: the plain one cannot match), then plays the truth.
  const int play = run_program(
      {bin("pf-bag-play"), "play", recording.string(), "--topics", "pf/sim/truth", "--wait-readers", "1",
       "--match-timeout", "30", "--quiet", "--domain", domain, "--security", sec.string()},
      dir / "play.out", dir / "play.err", Seconds(90.0));
  EXPECT_EQ(play, 0) << read_file(dir / "play.err");
  const auto echoed = secure_echo.wait(Seconds(30.0));
  EXPECT_TRUE(exited_zero(echoed)) << (echoed ? describe_status(*echoed) : "still waiting for samples")
                                   << "\n"
                                   << read_file(dir / "secure-echo.out");
  const std::string rows = read_file(dir / "secure-echo.out");
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 21) << rows;  // the header and 20 samples
  EXPECT_TRUE(plain_echo.running()) << "pf-topic without credentials heard the secure domain:\n"
                                    << read_file(dir / "plain-echo.out");
  plain_echo.signal(SIGTERM);
  plain_echo.wait(Seconds(10.0));
  EXPECT_EQ(read_file(dir / "plain-echo.out").find("position"), std::string::npos)
      << read_file(dir / "plain-echo.out");

  // Every topic of the recording: pf/vehicle/command is the controller's alone.
  const int all = run_program({bin("pf-bag-play"), "play", recording.string(), "--quiet", "--domain", domain,
                               "--security", sec.string()},
                              dir / "play-all.out", dir / "play-all.err", Seconds(60.0));
  EXPECT_NE(all, 0);
  EXPECT_NE(
      read_file(dir / "play-all.err")
          .find(
              "pf/vehicle/command: the DDS-Security permissions of 'pf-bag-play' do not allow publishing it"),
      std::string::npos)
      << read_file(dir / "play-all.err");

  // --identity picks another one of the PKI, and one it lacks is refused naming the file.
  const int missing = run_program({bin("pf-topic"), "list", "--wait", "0", "--domain", domain, "--security",
                                   sec.string(), "--identity", "pf-nobody"},
                                  dir / "missing.out", dir / "missing.err", Seconds(30.0));
  EXPECT_EQ(missing, 1);
  EXPECT_NE(one_line(read_file(dir / "missing.err")).find("identities/pf-nobody/cert.pem: no such file"),
            std::string::npos)
      << read_file(dir / "missing.err");
}

}  // namespace
}  // namespace pf::test

#pragma once

// The application skeleton every passiflight service uses:
//
//   int main(int argc, char** argv) {
//       pf::dds::CommonOptions common;
//       CLI::App app{"pf-controller"};
//       pf::dds::add_common_options(app, common);
//       CLI11_PARSE(app, argc, argv);
//       return pf::dds::guarded_main("pf-controller", [&] {
//           pf::dds::setup_logging("pf-controller", common.log_level);
//           pf::dds::Participant participant(common.domain, "pf-controller");
//           pf::dds::HealthPublisher health(participant, common.vehicle, "pf-controller");
//           ...
//           while (!pf::dds::StopSignal::wait_for(period)) { ... }
//           return 0;
//       });
//   }

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

#include "dds/participant.hpp"
#include "dds/stop_signal.hpp"
#include "dds/topics.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::dds {

struct CommonOptions {
  std::string config_path;
  std::uint32_t domain = 0;
  std::uint32_t vehicle = 1;
  std::string log_level = "info";
};

// --config FILE, --domain N (0..232), --vehicle ID, --log-level trace|debug|info|warn|error, and
// the security options below.
void add_common_options(CLI::App& app, CommonOptions& options);
// --security DIR (PF_DDS_SECURITY) and --identity NAME (PF_DDS_IDENTITY), for tools without the rest.
void add_security_options(CLI::App& app);

// Replaces spdlog's default logger by one that writes to stderr with `process_name` in every
// line, and forwards Fast DDS's own log into it. Throws std::invalid_argument on an unknown level.
// Then applies the real-time scheduling the launcher asked for (realtime_scheduling.hpp); a
// malformed request throws std::invalid_argument.
void setup_logging(const std::string& process_name, const std::string& level);

// Installs the StopSignal handlers, runs `body` and returns its exit code. Any exception is
// logged as ONE line "<process_name>: error: <what>" and turns into exit code 1.
int guarded_main(const std::string& process_name, const std::function<int()>& body);

// Runs a service's loop inside guarded_main's body. Its exception is logged at once, in guarded_main's
// one-line form, and reaches guarded_main as already said: the body's DDS entities are deleted only
// after, and deleting a writer matched to a crashed peer's shared-memory reader can take until that
// peer's lease runs out (5 s), which would hold back the reason a user is waiting for.
int run_loop(const std::string& process_name, const std::function<int()>& loop);

// Publishes pf::msg::NodeHealth for (vehicle, node) on pf/health (transient_local, so late
// subscribers see the current state).
class HealthPublisher {
 public:
  HealthPublisher(Participant& participant, std::uint32_t vehicle, std::string node);
  // Publishes immediately with this process's pid and a CLOCK_REALTIME stamp. `detail` is cut
  // to the IDL bound (256 characters). Returns false if DDS refused the sample.
  bool set(std::uint8_t state, const std::string& detail);
  std::uint8_t state() const;

 private:
  Writer<pf::msg::NodeHealth> writer_;
  mutable std::mutex mutex_;
  pf::msg::NodeHealth message_;
};

}  // namespace pf::dds

// pf-mocap-emulator: a motion-capture server on the real wire protocol (NatNet or VRPN), serving
// the simulated vehicle's truth, so a realtime flight closes its loop through the protocol and
// pf-mocap's client exactly as it would with Motive or Vicon Tracker. Loopback by default.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <map>
#include <mutex>
#include <sstream>

#include "dds/app.hpp"
#include "mocap/replay_source.hpp"
#include "mocap_emulator/natnet_server.hpp"
#include "mocap_emulator/vrpn_server.hpp"
#include "mocap_source/axes.hpp"

namespace {

using pf::mocap_source::RigidBody;

struct Body {
  std::string name;
  uint32_t vehicle = 1;
};

// One protocol server, as the main loop drives it.
class EmulatedSystem {
 public:
  virtual ~EmulatedSystem() = default;
  virtual bool start(std::string* why) = 0;
  virtual uint16_t port() const = 0;
  virtual void service(std::chrono::milliseconds timeout) = 0;
  virtual void send(const std::vector<RigidBody>& bodies, double latency_s) = 0;
  virtual bool inject(const std::string& fault) = 0;  // false: unknown fault name
  virtual std::string stats() const = 0;
};

class NatNetSystem final : public EmulatedSystem {
 public:
  NatNetSystem(const std::string& bind, uint16_t port, uint8_t major, uint8_t minor,
               const std::vector<Body>& bodies)
      : server_([&] {
          pf::mocap_source::natnet::ServerConfig c;
          c.bind_address = bind;
          c.command_port = port;
          c.major = major;
          c.minor = minor;
          return c;
        }()) {
    std::vector<pf::mocap_source::natnet::ModelBody> models;
    for (std::size_t i = 0; i < bodies.size(); ++i)
      models.push_back({bodies[i].name, static_cast<int32_t>(i + 1), -1});
    server_.set_bodies(models);
  }
  bool start(std::string* why) override { return server_.start(why); }
  uint16_t port() const override { return server_.port(); }
  void service(std::chrono::milliseconds timeout) override { server_.service(timeout); }
  void send(const std::vector<RigidBody>& bodies, double latency_s) override {
    server_.send_frame(bodies, latency_s);
  }
  bool inject(const std::string& fault) override {
    using F = pf::mocap_source::natnet::NatNetServer::Fault;
    static const std::map<std::string, F> kFaults = {{"truncated", F::Truncated},
                                                     {"wrong-count", F::WrongCount},
                                                     {"nan", F::NaN},
                                                     {"tracking-lost", F::TrackingLost},
                                                     {"frame-jump", F::FrameJump}};
    if (fault == "duplicate") {
      server_.resend_last_frame();
      return true;
    }
    auto it = kFaults.find(fault);
    if (it == kFaults.end()) return false;
    server_.inject(it->second);
    return true;
  }
  std::string stats() const override {
    const auto s = server_.stats();
    return std::to_string(s.frames_sent) + " frames sent, " + std::to_string(s.connects) + " connects";
  }

 private:
  pf::mocap_source::natnet::NatNetServer server_;
};

class VrpnSystem final : public EmulatedSystem {
 public:
  VrpnSystem(const std::string& bind, uint16_t port, const std::vector<Body>& bodies)
      : server_([&] {
          pf::mocap_source::vrpn::ServerConfig c;
          c.address = bind;
          c.port = port;
          for (const auto& b : bodies) c.trackers.push_back(b.name);
          return c;
        }()) {}
  bool start(std::string* why) override { return server_.start(why); }
  uint16_t port() const override { return server_.port(); }
  void service(std::chrono::milliseconds timeout) override { server_.service(timeout); }
  void send(const std::vector<RigidBody>& bodies, double) override {
    // VRPN has no tracked flag: a lost body is simply not reported.
    for (const auto& b : bodies) {
      if (b.tracked) server_.send_pose(b.name, b.position, b.orientation);
    }
    ++sent_;
  }
  bool inject(const std::string& fault) override {
    using F = pf::mocap_source::vrpn::Fault;
    static const std::map<std::string, F> kFaults = {{"truncated", F::Truncated},
                                                     {"bad-length", F::BadLength},
                                                     {"nan", F::NaN},
                                                     {"unknown-type", F::UnknownType}};
    auto it = kFaults.find(fault);
    if (it == kFaults.end()) return false;
    server_.inject(it->second);
    return true;
  }
  std::string stats() const override { return std::to_string(sent_) + " frames sent"; }

 private:
  pf::mocap_source::vrpn::VrpnServer server_;
  uint64_t sent_ = 0;
};

struct TimedFault {
  std::string kind;
  double at_s;
};

TimedFault parse_fault(const std::string& text) {
  const auto at = text.find('@');
  if (at == std::string::npos) throw std::invalid_argument("--fault '" + text + "': expected KIND@SECONDS");
  TimedFault f{text.substr(0, at), 0.0};
  try {
    std::size_t used = 0;
    f.at_s = std::stod(text.substr(at + 1), &used);
    if (used != text.size() - at - 1 || !(f.at_s >= 0)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--fault '" + text + "': SECONDS must be a number >= 0");
  }
  return f;
}

Body parse_body(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0)
    throw std::invalid_argument("--body '" + text + "': expected NAME:VEHICLE");
  Body b{text.substr(0, colon), 0};
  try {
    b.vehicle = static_cast<uint32_t>(std::stoul(text.substr(colon + 1)));
  } catch (const std::exception&) {
    throw std::invalid_argument("--body '" + text + "': VEHICLE must be an integer");
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-mocap-emulator: a NatNet (OptiTrack Motive) or VRPN tracker server on the real wire\n"
      "protocol, serving the simulated truth (pf/sim/truth) of each body's vehicle at a fixed rate, in\n"
      "the system's axes. Packets are built here from the protocol descriptions, sharing no code with\n"
      "pf-mocap's clients. Bad frames on request (--fault), or silence (--stop-after).\n"
      "  reads:  pf/sim/truth (realtime)\n"
      "  serves: NatNet unicast on --bind:--port (1510), or VRPN over TCP (3883)",
      "pf-mocap-emulator"};
  pf::dds::add_common_options(app, common);
  std::string protocol, bind = "127.0.0.1", axes = "z-up", natnet_version = "4.1";
  int port = -1;
  double rate_hz = 100.0, latency_s = 0.0, stop_after_s = 0.0;
  std::vector<std::string> body_args, fault_args;
  app.add_option("protocol", protocol, "natnet | vrpn")->required()->check(CLI::IsMember({"natnet", "vrpn"}));
  app.add_option("--bind", bind, "Address to serve on")->capture_default_str();
  app.add_option("--port", port, "Port (default: natnet 1510, vrpn 3883; 0: any free one, printed)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--rate", rate_hz, "Frames per second")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 2000.0));
  app.add_option("--axes", axes, "The system's axes: z-up | y-up (Motive's default)")
      ->capture_default_str()
      ->check(CLI::IsMember({"z-up", "y-up"}));
  app.add_option("--latency", latency_s, "System latency reported in NatNet frames [s]")
      ->capture_default_str();
  app.add_option("--natnet-version", natnet_version, "3.0 | 3.1 | 4.0 | 4.1")
      ->capture_default_str()
      ->check(CLI::IsMember({"3.0", "3.1", "4.0", "4.1"}));
  app.add_option("--body", body_args, "NAME:VEHICLE (repeatable; default vehicle<ID>:<ID> for --vehicle)");
  app.add_option("--fault", fault_args,
                 "KIND@SECONDS after the first truth (repeatable). natnet: truncated, wrong-count, nan, "
                 "tracking-lost, frame-jump, duplicate; vrpn: truncated, bad-length, nan, unknown-type");
  app.add_option("--stop-after", stop_after_s,
                 "Stop serving frames this many seconds after the first truth (0: never)");
  std::string recording;
  app.add_option(
         "--recording", recording,
         "Serve the pf/mocap/pose of an MCAP recording (vehicle<ID> bodies, paced as recorded) instead "
         "of the live truth")
      ->check(CLI::ExistingFile);
  bool synthetic = false;
  app.add_flag(
      "--synthetic", synthetic,
      "Serve the bodies on circles (radius 1 m, 0.5 Hz, one phase each) instead of the truth: benchmarks "
      "and demos without a plant");
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main("pf-mocap-emulator", [&] {
    pf::dds::setup_logging("pf-mocap-emulator", common.log_level);
    std::vector<Body> bodies;
    for (const auto& b : body_args) bodies.push_back(parse_body(b));
    if (bodies.empty()) bodies.push_back({"vehicle" + std::to_string(common.vehicle), common.vehicle});
    std::vector<TimedFault> faults;
    for (const auto& f : fault_args) faults.push_back(parse_fault(f));
    const auto up = pf::mocap_source::parse_up_axis(axes);
    const Eigen::Matrix3d world_to_system = pf::mocap_source::system_to_world(up).transpose();

    // A recording replaces the truth; the recorded poses keep their own pace, the frames go out at
    // --rate with the newest one due.
    std::unique_ptr<pf::mocap::ReplaySource> replay;
    if (!recording.empty()) {
      replay = std::make_unique<pf::mocap::ReplaySource>(recording, 1.0);
      replay->open(nullptr);
    }
    std::unique_ptr<EmulatedSystem> system;
    if (protocol == "natnet") {
      const auto major = static_cast<uint8_t>(natnet_version[0] - '0'),
                 minor = static_cast<uint8_t>(natnet_version[2] - '0');
      system = std::make_unique<NatNetSystem>(bind, static_cast<uint16_t>(port < 0 ? 1510 : port), major,
                                              minor, bodies);
    } else {
      system = std::make_unique<VrpnSystem>(bind, static_cast<uint16_t>(port < 0 ? 3883 : port), bodies);
    }
    // Refused before anything is served: a typo must not turn into a flight without its fault.
    const std::vector<std::string> kinds =
        protocol == "natnet" ? std::vector<std::string>{"truncated",     "wrong-count", "nan",
                                                        "tracking-lost", "frame-jump",  "duplicate"}
                             : std::vector<std::string>{"truncated", "bad-length", "nan", "unknown-type"};
    for (const auto& f : faults) {
      if (std::find(kinds.begin(), kinds.end(), f.kind) == kinds.end()) {
        throw std::invalid_argument("--fault: unknown kind '" + f.kind + "' for " + protocol);
      }
    }
    std::string why;
    if (!system->start(&why)) throw std::runtime_error(protocol + " server: " + why);
    spdlog::info("{} on {}:{} at {} Hz, axes {}, {} bodies", protocol, bind, system->port(), rate_hz, axes,
                 bodies.size());

    pf::dds::Participant participant(common.domain, "pf-mocap-emulator",
                                     pf::dds::participant_profile_for(pf::dds::QosSet::Realtime));
    pf::dds::HealthPublisher health(participant, common.vehicle, "pf-mocap-emulator");
    std::mutex mutex;
    std::map<uint32_t, pf::msg::SimTruth> truth;
    auto reader = participant.make_reader<pf::msg::SimTruthPubSubType>(
        pf::dds::kSimTruth,
        [&](const pf::msg::SimTruth& t) {
          std::lock_guard lock(mutex);
          truth[t.vehicle_id()] = t;
        },
        pf::dds::QosSet::Realtime);
    health.set(pf::msg::HEALTH_READY, protocol + " on port " + std::to_string(system->port()));

    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
    auto next = std::chrono::steady_clock::now();
    std::optional<std::chrono::steady_clock::time_point> first_truth;
    std::size_t fault_index = 0;
    bool stopped = false;
    while (!pf::dds::StopSignal::requested()) {
      const auto now = std::chrono::steady_clock::now();
      system->service(std::chrono::duration_cast<std::chrono::milliseconds>(std::max(next - now, now - now)));
      if (std::chrono::steady_clock::now() < next) continue;
      next += period;
      if (std::chrono::steady_clock::now() - next > period) next = std::chrono::steady_clock::now() + period;
      std::vector<RigidBody> frame;
      if (replay) {
        auto recorded = replay->next(std::chrono::milliseconds(0));
        if (!recorded) continue;
        for (auto& rb : recorded->bodies) {
          for (std::size_t i = 0; i < bodies.size(); ++i) {
            if (rb.name != "vehicle" + std::to_string(bodies[i].vehicle)) continue;
            RigidBody out = rb;
            out.name = bodies[i].name;
            out.id = static_cast<int32_t>(i + 1);
            out.position = world_to_system * rb.position;
            out.orientation = Eigen::Quaterniond(world_to_system) * rb.orientation;
            frame.push_back(out);
          }
        }
      } else if (synthetic) {
        static const auto t0 = std::chrono::steady_clock::now();
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (std::size_t i = 0; i < bodies.size(); ++i) {
          RigidBody rb;
          rb.name = bodies[i].name;
          rb.id = static_cast<int32_t>(i + 1);
          const double phase =
              M_PI * t + 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(bodies.size());
          rb.position = world_to_system * Eigen::Vector3d(std::cos(phase), std::sin(phase), 1.0);
          rb.orientation = Eigen::Quaterniond(world_to_system) *
                           Eigen::Quaterniond(Eigen::AngleAxisd(phase, Eigen::Vector3d::UnitZ()));
          frame.push_back(rb);
        }
      } else {
        std::lock_guard lock(mutex);
        for (std::size_t i = 0; i < bodies.size(); ++i) {
          auto it = truth.find(bodies[i].vehicle);
          if (it == truth.end()) continue;
          RigidBody rb;
          rb.name = bodies[i].name;
          rb.id = static_cast<int32_t>(i + 1);
          const auto& p = it->second.position();
          const auto& q = it->second.orientation();
          rb.position = world_to_system * Eigen::Vector3d(p[0], p[1], p[2]);
          rb.orientation = Eigen::Quaterniond(world_to_system) * Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
          frame.push_back(rb);
        }
      }
      if (frame.empty()) continue;
      if (!first_truth) first_truth = std::chrono::steady_clock::now();
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - *first_truth).count();
      if (stop_after_s > 0 && t >= stop_after_s) {
        if (!stopped) {
          spdlog::warn("stopped serving frames at t = {:.3f} s (--stop-after)", t);
          health.set(pf::msg::HEALTH_DEGRADED, "stopped serving (--stop-after)");
        }
        stopped = true;
        continue;
      }
      while (fault_index < faults.size() && t >= faults[fault_index].at_s) {
        const auto& f = faults[fault_index++];
        if (!system->inject(f.kind))
          throw std::invalid_argument("--fault: unknown kind '" + f.kind + "' for " + protocol);
        spdlog::warn("fault injected at t = {:.3f} s: {}", t, f.kind);
      }
      system->send(frame, latency_s);
    }
    spdlog::info("stopped: {}", system->stats());
    health.set(pf::msg::HEALTH_STOPPING, "stopped");
    return 0;
  });
}

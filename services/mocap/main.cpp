// pf-mocap: the motion-capture bridge. Publishes each rigid body's pose and velocity estimate.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <optional>

#include "control/pbc_config.hpp"
#include "dds/app.hpp"
#include "mocap/backend_factory.hpp"
#include "mocap/dds_pose_sink.hpp"
#include "sim/frame_schedule.hpp"
#include "support/clock_qos.hpp"
#include "support/close_guard.hpp"

int main(int argc, char** argv) {
  pf::dds::CommonOptions common;
  CLI::App app{
      "pf-mocap: motion-capture bridge. Config 'type:' chooses the system:\n"
      "  sim    measurement model over the plant's truth (rate, latency, the paper's noise, dropouts;\n"
      "         'none'/'ideal' = exact truth incl. velocity); lockstep or realtime\n"
      "  mock   fixed rigid bodies at a fixed rate (realtime)\n"
      "  replay the poses of an MCAP recording, paced by their log times (realtime)\n"
      "  natnet OptiTrack Motive over NatNet 3.0-4.1, unicast (realtime)\n"
      "  vrpn   a VRPN tracker server, e.g. Motive, Vicon Tracker, Qualisys (realtime)\n"
      "Real systems: 'bodies:' maps rigid-body names to vehicle ids, 'axes: y-up|z-up' converts to\n"
      "ENU, a velocity is estimated where the system gives none (services/mocap/mocap.yaml).\n"
      "  reads:  pf/sim/truth (sim; in lockstep without latency pf/lockstep/truth, the truth of\n"
      "          the steps it answers only) and pf/lockstep/clock, the mocap system's network stream\n"
      "  writes: pf/mocap/pose (MocapPose), pf/lockstep/ack (lockstep), pf/health",
      "pf-mocap"};
  pf::dds::add_common_options(app, common);
  std::string clock, profile, noise, fault, lockstep_node;
  std::optional<double> rate;
  std::optional<uint64_t> seed;
  app.add_option("--clock", clock, "lockstep | realtime (overrides the config)");
  app.add_option("--profile", profile, "Controller profile whose position rate is the default mocap rate");
  app.add_option("--rate", rate, "Mocap frame rate [Hz]");
  app.add_option("--noise", noise, "Measurement noise: none | ideal | paper")
      ->check(CLI::IsMember({"none", "ideal", "paper"}));
  app.add_option("--seed", seed, "Noise seed");
  app.add_option("--lockstep-node", lockstep_node,
                 "Lockstep: this source's ack name (default mocap) and health name pf-<name>; a second\n"
                 "simulated mocap needs its own, listed in the plant's --sensors");
  app.add_option(
      "--fault", fault,
      "Lockstep fault injection (sim backend) from simulated time SECONDS: stop@S (no more poses), "
      "freeze@S (the same pose with new stamps), untracked@S (tracking_valid false), exit@S (the\n"
      "process dies at once, as in a crash: its lockstep promise, if any, stays unkept)");
  CLI11_PARSE(app, argc, argv);

  return pf::dds::guarded_main("pf-mocap", [&] {
    pf::dds::setup_logging("pf-mocap", common.log_level);
    auto config = pf::mocap::load_mocap_config(common.config_path);
    if (!clock.empty()) config.clock = pf::service::parse_clock_mode(clock);
    if (!profile.empty()) config.profile = profile;
    if (!noise.empty()) config.sim.noise = noise == "ideal" ? "none" : noise;
    if (seed) config.sim.seed = *seed;
    if (rate) config.rate_hz = *rate;
    if (!fault.empty()) config.fault = fault;
    if (!lockstep_node.empty()) {
      if (const std::string why = pf::service::lockstep_node_problem(lockstep_node); !why.empty())
        throw std::runtime_error("--lockstep-node: " + why);
      config.lockstep_node = lockstep_node;
    }
    const std::string health_name = "pf-" + config.lockstep_node;
    const double hz =
        config.rate_hz > 0 ? config.rate_hz : pf::control::load_profile(config.profile).position_rate_hz;
    // Any rate: its frames fall on the plant's first step at or after each frame time.
    const auto period = pf::sim::FrameSchedule::period_of(hz);

    pf::dds::Participant participant(common.domain, "pf-mocap",
                                     pf::service::participant_profile(config.clock));
    pf::dds::HealthPublisher health(participant, common.vehicle, health_name);
    pf::mocap::DdsPoseSink sink(participant, pf::service::qos_set(config.clock));
    auto backend = pf::mocap::make_backend(config, participant, health, common.vehicle, period);
    pf::service::CloseParticipantFirst close_first(participant);
    if (config.type == "sim") {
      spdlog::info("type sim at {} Hz, noise {}, clock {}", hz, config.sim.noise,
                   pf::service::to_string(config.clock));
    } else {
      spdlog::info("type {}, axes {}, {} bodies", backend->name(), config.axes,
                   config.bodies.empty() ? 1 : config.bodies.size());
    }
    health.set(pf::msg::HEALTH_READY, std::string("backend ") + backend->name());
    const int rc = pf::dds::run_loop("pf-mocap", [&] { return backend->run(sink); });
    health.set(pf::msg::HEALTH_STOPPING, "stopped");
    return rc;
  });
}

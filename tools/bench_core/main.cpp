// pf-bench-core: per-call cost of the steady-state loops, from Google Benchmark. Inputs change a
// little every iteration so that no result can be computed once and reused.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>

#include "control/pbc_config.hpp"
#include "control/pbc_controller.hpp"
#include "controller/controller_core.hpp"
#include "dds/rtps_screen.hpp"
#include "mcap/writer.hpp"
#include "sim/plant.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

const pf::control::ControllerProfile& lab() {
  static const pf::control::ControllerProfile profile = pf::control::load_profile("lab");
  return profile;
}

// A hover near the set-point, moving slightly with the iteration count.
Vector3d wobble(std::size_t i, double amplitude) {
  const double s = static_cast<double>(i % 1000) * 1e-3;
  return Vector3d(amplitude * s, -amplitude * s, 1.0 + 0.5 * amplitude * s);
}

Quaterniond tilt(std::size_t i) {
  return Quaterniond(Eigen::AngleAxisd(1e-3 * static_cast<double>(i % 100), Vector3d::UnitX()));
}

void PositionLoop(benchmark::State& state) {
  pf::control::PbcController pbc(lab().pbc);
  pf::control::Reference reference;
  reference.position = Vector3d(0, 0, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pbc.update_position(wobble(i, 0.01), wobble(i, 0.001), reference, 0.01 * i));
    ++i;
  }
}
BENCHMARK(PositionLoop);

void AttitudeLoop(benchmark::State& state) {
  pf::control::PbcController pbc(lab().pbc);
  pf::control::Reference reference;
  reference.position = Vector3d(0, 0, 1);
  pbc.update_position(Vector3d(0.1, 0, 0.9), Vector3d::Zero(), reference, 0.0);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pbc.update_attitude(tilt(i), wobble(i, 0.01)));
    ++i;
  }
}
BENCHMARK(AttitudeLoop);

// One position-loop update and one attitude-loop update: the dearest step there is.
void BothLoops(benchmark::State& state) {
  pf::control::PbcController pbc(lab().pbc);
  pf::control::Reference reference;
  reference.position = Vector3d(0, 0, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    pbc.update_position(wobble(i, 0.01), wobble(i, 0.001), reference, 0.01 * i);
    benchmark::DoNotOptimize(pbc.update_attitude(tilt(i), wobble(i, 0.01)));
    ++i;
  }
}
BENCHMARK(BothLoops);

// What pf-controller runs per attitude step of the lab profile (500 Hz): the watchdog, the
// attitude loop, and every fifth step a pose with its position loop.
void ControllerCoreLabStep(benchmark::State& state) {
  pf::controller::ControllerCore core(lab());
  core.set_arm_when_ready(true);
  pf::control::Reference reference;
  reference.position = Vector3d(0, 0, 1);
  core.accept_setpoint(reference, 0);
  const Vector3d g(0, 0, lab().pbc.gravity);
  std::size_t i = 0;
  uint64_t now = 0;
  for (auto _ : state) {
    if (i % 5 == 0) core.on_pose(wobble(i, 0.01), tilt(i), wobble(i, 0.001), true, now, now);
    benchmark::DoNotOptimize(core.on_attitude(tilt(i), wobble(i, 0.01), now, g));
    // The set-point re-sent every second, as the mission does.
    if (i % 500 == 0) core.accept_setpoint(reference, now);
    now += 2'000'000;
    ++i;
  }
}
BENCHMARK(ControllerCoreLabStep);

// One plant step of the lab profile (2 ms): saturation, ground, RK4 in `substeps` pieces,
// divergence check. Thrust and torque dither around the hover so the state keeps changing; the
// plant starts afresh every 4096 steps (outside the timing) so it never drifts out of its envelope.
void PlantStep(benchmark::State& state) {
  pf::sim::PlantConfig config;
  config.vehicle = {lab().pbc.mass_kg, lab().pbc.gravity, lab().pbc.inertia_diag};
  config.substeps = static_cast<uint32_t>(state.range(0));
  pf::sim::RigidBodyState initial;
  initial.position = Vector3d(0, 0, 1);
  std::optional<pf::sim::Plant> plant;
  plant.emplace(config, initial);
  const double weight = config.vehicle.mass_kg * config.vehicle.gravity;
  std::size_t i = 0;
  for (auto _ : state) {
    if (i % 4096 == 4095) {
      state.PauseTiming();
      if (plant->diverged())
        state.SkipWithError(("the plant diverged: " + plant->divergence_reason()).c_str());
      plant.emplace(config, initial);
      state.ResumeTiming();
    }
    pf::sim::ActuatorInput input;
    input.thrust = weight * (1.0 + 1e-3 * (static_cast<double>(i % 7) - 3.0));
    input.torque_body = Vector3d(1e-5 * (static_cast<double>(i % 5) - 2.0), 0, 0);
    benchmark::DoNotOptimize(plant->step(input, 0.002));
    ++i;
  }
}
BENCHMARK(PlantStep)->Arg(1)->Arg(4);

// The recorder's per-message cost: one write of a message the size of a SimTruth sample (about
// 170 bytes of CDR) into chunked MCAP, compression per argument (0 none, 1 zstd, 2 lz4); chunks are
// compressed and written to a file in the temporary directory as they fill.
void McapWrite(benchmark::State& state) {
  const auto compression = static_cast<pf::mcap::Compression>(state.range(0));
  const auto path = std::filesystem::temp_directory_path() / ("pf-bench-core-" + std::to_string(::getpid()) +
                                                              "-" + std::to_string(state.range(0)) + ".mcap");
  pf::mcap::Writer writer;
  writer.open(path, {.compression = compression});
  const uint16_t schema = writer.add_schema("pf::msg::SimTruth", "ros2idl", "struct SimTruth {};");
  const uint16_t channel = writer.add_channel(schema, "pf/sim/truth", "cdr");
  std::array<std::byte, 172> message{};
  uint32_t sequence = 0;
  uint64_t t = 0;
  for (auto _ : state) {
    // A changing stamp and step, as in a flight; the rest compresses like real doubles would not,
    // so the payload varies too.
    for (std::size_t k = 0; k < message.size(); k += 8)
      message[k] = static_cast<std::byte>(sequence * 31 + k);
    writer.write(channel, sequence++, t, t, message.data(), message.size());
    t += 2'000'000;
  }
  writer.close();
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(message.size()));
}
BENCHMARK(McapWrite)->Arg(0)->Arg(1)->Arg(2);

}  // namespace

// What every UDP datagram a participant receives costs before Fast DDS parses it: a realtime IMU
// sample as Fast DDS sends it (INFO_DST, INFO_TS, DATA, its statistics submessage last).
void RtpsScreen(benchmark::State& state) {
  std::vector<uint8_t> d = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  d.resize(20, 0x5a);
  const auto add = [&d](uint8_t id, uint16_t length) {
    d.insert(d.end(), {id, 0x01, static_cast<uint8_t>(length & 0xff), static_cast<uint8_t>(length >> 8)});
    d.resize(d.size() + length, 0);
  };
  add(0x0e, 12);
  add(0x09, 8);
  add(0x15, 180);
  add(pf::dds::kStatisticsSubmessageId, 56);
  std::size_t forwarded = 0;
  for (auto _ : state) {
    const auto r = pf::dds::screen_rtps(d.data(), d.size());
    forwarded += r.forward_size;
    benchmark::DoNotOptimize(forwarded);
  }
  if (forwarded == 0) state.SkipWithError("the screen dropped a well-formed datagram");
}
BENCHMARK(RtpsScreen);

BENCHMARK_MAIN();

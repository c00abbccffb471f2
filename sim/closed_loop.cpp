#include "sim/closed_loop.hpp"

namespace pf::sim {

ClosedLoopResult run_closed_loop(const ClosedLoopConfig& config, const mission::Mission& mission,
                                 const std::function<void(const StepRecord&)>& on_step) {
  const LoopTiming& timing = config.timing;
  control::PbcController controller(config.profile.pbc);
  MocapMeasurementModel mocap(config.noise, config.seed);
  ImuMeasurementModel imu(config.noise, config.seed);
  FlightMetrics metrics;
  ClosedLoopResult result;

  Plant plant({config.vehicle, config.actuator_limits, config.ground, timing.plant_substeps}, config.initial);

  StepRecord rec;
  rec.truth = plant.state();
  const uint64_t steps = timing.steps_for(config.duration_s);
  const double dt_att = timing.attitude_period_s();
  for (uint64_t k = 0; k < steps; ++k) {
    rec.step = k;
    rec.t = timing.time_s(k);
    const uint64_t stamp = timing.stamp_ns(k);
    rec.reference = mission.reference_at(stamp);
    rec.position_updated = timing.position_due(k);
    if (rec.position_updated) {
      rec.pose = mocap.measure(rec.truth);
      // The position loop sees the set-point in force when it samples, as the distributed
      // controller does.
      rec.position = controller.update_position(rec.pose.position, rec.pose.velocity, rec.reference, rec.t);
      metrics.add_measured(timing.position_period_s(), rec.pose.position, rec.reference.position);
    }
    const ImuMeasurement imu_sample = imu.measure(rec.truth);
    rec.command = controller.update_attitude(imu_sample.orientation, imu_sample.omega_body);
    metrics.add_truth(dt_att, rec.truth.position, rec.truth.orientation, rec.reference.position);
    metrics.add_command(rec.command.thrust, rec.command.torque_body);
    if (on_step) on_step(rec);

    plant.step({rec.command.thrust, rec.command.torque_body}, dt_att);
    rec.truth = plant.state();
    result.steps = k + 1;
    if (plant.diverged()) {
      result.diverged = true;
      result.divergence_reason = plant.divergence_reason();
      result.divergence_time_s = timing.time_s(k + 1);
      break;
    }
  }
  metrics.finish(rec.truth.position, mission.reference_at(timing.stamp_ns(result.steps)).position);
  result.summary = metrics.summary();
  result.final_state = rec.truth;
  result.touchdowns = plant.touchdowns();
  result.max_touchdown_speed_mps = plant.max_touchdown_speed_mps();
  return result;
}

}  // namespace pf::sim

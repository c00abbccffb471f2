#pragma once
// A recorded flight as the analysis needs it, and the analysis itself: the same metrics, in the
// same order of arithmetic, as pf-reproduce computes in-process — so a distributed lockstep flight
// can be compared with it to the last bit.
#include <functional>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"

namespace pf::report {

struct TruthSample {
  uint64_t stamp_ns = 0, step = 0;
  sim::RigidBodyState state;
};
struct PoseSample {
  uint64_t stamp_ns = 0;
  bool tracking_valid = true;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};
struct SetpointSample {
  uint64_t stamp_ns = 0;
  control::Reference reference;
};
struct CommandSample {
  uint64_t state_stamp_ns = 0;
  double thrust = 0.0;
  Eigen::Vector3d torque_body = Eigen::Vector3d::Zero();
};
struct StatusSample {
  uint64_t stamp_ns = 0;
  control::PositionLoopOutput position;
};

struct FlightLog {
  std::vector<TruthSample> truth;
  std::vector<PoseSample> poses;
  std::vector<SetpointSample> setpoints;
  std::vector<CommandSample> commands;
  std::vector<StatusSample> statuses;
};

// Reads pf-logger's per-topic CSV files from `dir`, keeping one vehicle's samples.
FlightLog load_csv_log(const std::string& dir, uint32_t vehicle);

struct FlightAnalysis {
  uint64_t steps = 0;
  sim::LoopTiming timing;
  sim::FlightSummary summary;
};

// Throws std::runtime_error when the log cannot be a complete lockstep flight (no truth, missing
// commands, irregular steps).
FlightAnalysis analyse(const FlightLog& log, const std::function<void(const sim::StepRecord&)>& on_step = {});

}  // namespace pf::report

#pragma once
// What pf-px4-emulator's --report JSON is made of, DDS-free so its keys are unit-tested.
#include <cstdint>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "px4_emulator/commander.hpp"

namespace pf::px4emu {

// Samples per second over the last `window_s`, from receive times.
class RateMeter {
 public:
  explicit RateMeter(double window_s = 2.0) : window_us_(static_cast<std::uint64_t>(window_s * 1e6)) {}
  void add(std::uint64_t t_us);
  double rate_hz(std::uint64_t now_us) const;

 private:
  std::uint64_t window_us_;
  std::deque<std::uint64_t> times_;
};

// Per input topic: what arrived and what did not fit the release's layout.
struct InputStats {
  std::size_t expected_body = 0;
  std::uint64_t received = 0;
  std::uint64_t layout_mismatches = 0;
  std::size_t last_mismatch_body = 0;  // body size (after the 4-byte header) of the last misfit
  std::string last_mismatch;           // "size" | "encapsulation" | "too short"
  std::uint64_t last_warn_us = 0;
  std::uint64_t warned_at_count = 0;
};

struct VisualOdometryStats {
  std::uint64_t received = 0;
  std::uint64_t invalid = 0;
  std::map<std::string, std::uint64_t> invalid_reasons;
  RateMeter rate{2.0};
  std::int64_t last_sample_offset_us = 0;  // timestamp_sample - receive time
  std::uint64_t last_receive_us = 0;
};

// Reasons a VisualOdometry sample would not be fused by EKF2 as sent; empty = fine.
std::string visual_odometry_problem(const VehicleOdometry& m);

nlohmann::json commander_json(const Commander& c, std::uint64_t now_us);

}  // namespace pf::px4emu

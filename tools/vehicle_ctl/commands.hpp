#pragma once
// The subcommands of pf-vehicle-ctl, each one DDS session.
#include <cstdint>
#include <optional>
#include <string>

#include "vehicle_ctl/vehicle_ctl.hpp"

namespace pf::vehicle_ctl {

struct Options {
  uint32_t domain = 0;
  uint32_t vehicle = 1;
  std::string sender;                  // who the vehicle logs as having asked
  double timeout_s = 5.0;              // for the vehicle to answer (and, without --wait-ready, to be heard)
  bool json = false;                   // one JSON object per line instead of text
  std::optional<double> wait_ready_s;  // arm: wait this long for `armable` before sending
  bool watch = false;                  // status: print until stopped
};

// arm / disarm / kill; returns the exit status (0: the vehicle confirmed).
int run_control(Action action, const Options& options);
// status; returns 0 once a vehicle status was printed, 1 if none was heard.
int run_status(const Options& options);

}  // namespace pf::vehicle_ctl

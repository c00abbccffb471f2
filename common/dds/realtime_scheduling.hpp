#pragma once
// Real-time scheduling for the control path, asked for per process in the launch file
// (`realtime: {fifo_priority: N, lock_memory: true}`), which the launcher passes on as
// PF_RT_FIFO_PRIORITY and PF_RT_LOCK_MEMORY. Applied at start, before any DDS thread exists, so
// every thread the process starts afterwards (Fast DDS's receive and event threads too) inherits
// the policy.
#include <optional>

namespace pf::dds {

struct RealtimeRequest {
  std::optional<int> fifo_priority;  // SCHED_FIFO priority, 1..99
  bool lock_memory = false;          // mlockall(MCL_CURRENT | MCL_FUTURE)
};

// Throws std::invalid_argument naming the variable and the value on anything but 1..99 / 0|1.
RealtimeRequest realtime_request_from_env();

// What the system refuses (no CAP_SYS_NICE, RLIMIT_MEMLOCK) is logged once as a warning with
// the reason, and the process runs on without it: a flight never fails for want of priority.
void apply_realtime(const RealtimeRequest& request);

}  // namespace pf::dds

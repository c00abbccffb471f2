#include "dds/realtime_scheduling.hpp"

#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace pf::dds {

RealtimeRequest realtime_request_from_env() {
  RealtimeRequest request;
  if (const char* p = std::getenv("PF_RT_FIFO_PRIORITY"); p != nullptr && *p != '\0') {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(p, &end, 10);
    if (errno != 0 || *end != '\0' || value < 1 || value > 99)
      throw std::invalid_argument(std::string("PF_RT_FIFO_PRIORITY='") + p +
                                  "': expected a SCHED_FIFO priority 1..99");
    request.fifo_priority = static_cast<int>(value);
  }
  if (const char* m = std::getenv("PF_RT_LOCK_MEMORY"); m != nullptr && *m != '\0') {
    const std::string text(m);
    if (text != "0" && text != "1")
      throw std::invalid_argument("PF_RT_LOCK_MEMORY='" + text + "': expected 0 or 1");
    request.lock_memory = text == "1";
  }
  return request;
}

void apply_realtime(const RealtimeRequest& request) {
  if (request.fifo_priority) {
    sched_param param{};
    param.sched_priority = *request.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      spdlog::warn("realtime: SCHED_FIFO priority {} refused ({}); running with the default scheduler",
                   *request.fifo_priority, std::strerror(errno));
    } else {
      spdlog::info("realtime: SCHED_FIFO priority {} for this process and its threads",
                   *request.fifo_priority);
    }
  }
  if (request.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      spdlog::warn(
          "realtime: memory not locked: mlockall refused ({}); pages may be swapped or faulted in late",
          std::strerror(errno));
    } else {
      spdlog::info("realtime: memory locked (mlockall, current and future)");
    }
  }
}

}  // namespace pf::dds

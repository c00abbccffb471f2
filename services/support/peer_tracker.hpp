#pragma once
// Follows pf/health so a service can wait until named peers say READY, instead of sleeping.
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "dds/app.hpp"

namespace pf::service {

class PeerTracker {
 public:
  PeerTracker(dds::Participant& participant, uint32_t vehicle);
  // True once every name in `nodes` reported HEALTH_READY for this vehicle; false on timeout or
  // stop. `missing` lists those that never did.
  bool wait_ready(const std::vector<std::string>& nodes, std::chrono::milliseconds timeout,
                  std::vector<std::string>* missing = nullptr);

 private:
  uint32_t vehicle_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, uint8_t> states_;
  dds::Reader<pf::msg::NodeHealth> reader_;
};

}  // namespace pf::service

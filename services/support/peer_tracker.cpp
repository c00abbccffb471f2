#include "support/peer_tracker.hpp"

namespace pf::service {

PeerTracker::PeerTracker(dds::Participant& participant, uint32_t vehicle) : vehicle_(vehicle) {
  reader_ = participant.make_reader<pf::msg::NodeHealthPubSubType>(dds::kHealth, [this](const pf::msg::NodeHealth& h) {
    if (h.vehicle_id() != vehicle_) return;
    {
      std::lock_guard lock(mutex_);
      states_[h.node().to_string()] = h.state();
    }
    cv_.notify_all();
  });
}

bool PeerTracker::wait_ready(const std::vector<std::string>& nodes, std::chrono::milliseconds timeout,
                             std::vector<std::string>* missing) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(mutex_);
  auto not_ready = [&] {
    std::vector<std::string> out;
    for (const auto& n : nodes) {
      auto it = states_.find(n);
      if (it == states_.end() || it->second != pf::msg::HEALTH_READY) out.push_back(n);
    }
    return out;
  };
  while (true) {
    auto pending = not_ready();
    if (pending.empty()) return true;
    if (dds::StopSignal::requested() || std::chrono::steady_clock::now() >= deadline) {
      if (missing) *missing = pending;
      return false;
    }
    cv_.wait_for(lock, std::chrono::milliseconds(50));
  }
}

}  // namespace pf::service

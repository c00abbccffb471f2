#include "dds/screened_transport.hpp"

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <mutex>

#include "dds/log_rate_limit.hpp"
#include "dds/rtps_screen.hpp"

namespace pf::dds {
namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

std::atomic<uint64_t> g_dropped{0};
std::atomic<uint64_t> g_statistics_cut{0};

// One line per window at most, whatever the flood: a log that grows per packet is itself a way
// to take a vehicle's computer down.
class DropReporter {
 public:
  void dropped(const char* reason, const Locator_t& from) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto d = limiter_.admit("dropped", LogRateLimiter::Clock::now());
    if (!d.log) return;
    spdlog::warn(
        "dropped {} malformed RTPS datagram(s) since the last such line (latest from {}:{}: {}); one line "
        "per "
        "{} s at most",
        d.suppressed_before + 1, IPLocator::ip_to_string(from), from.port, reason, kWindow.count());
  }

 private:
  static constexpr std::chrono::seconds kWindow{10};
  std::mutex mutex_;
  LogRateLimiter limiter_{1, kWindow};
};

DropReporter& reporter() {
  static DropReporter r;
  return r;
}

class ScreenedTransport final : public rtps::ChainingTransport {
 public:
  explicit ScreenedTransport(const ScreenedUdpDescriptor& d) : ChainingTransport(d) {}

  // The UDPv4 descriptor itself: whatever Fast DDS reads from it (buffer sizes, whitelist) is the
  // wrapped transport's.
  rtps::TransportDescriptorInterface* get_configuration() override {
    return low_level_transport_->get_configuration();
  }

  void shutdown() override { low_level_transport_->shutdown(); }

  bool send(eprosima::fastrtps::rtps::SenderResource* low, const octet* buffer, uint32_t size,
            eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low->send(buffer, size, begin, end, timeout);
  }

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    const RtpsScreenResult r = screen_rtps(buffer, size);
    if (r.forward_size == 0) {
      g_dropped.fetch_add(1, std::memory_order_relaxed);
      reporter().dropped(r.reason, remote);
      return;
    }
    if (r.statistics_cut) g_statistics_cut.fetch_add(1, std::memory_order_relaxed);
    next->OnDataReceived(buffer, static_cast<uint32_t>(r.forward_size), local, remote);
  }
};

}  // namespace

rtps::TransportInterface* ScreenedUdpDescriptor::create_transport() const {
  return new ScreenedTransport(*this);
}

ScreenCounts screen_counts() {
  return {g_dropped.load(std::memory_order_relaxed), g_statistics_cut.load(std::memory_order_relaxed)};
}

void log_screen_summary() {
  const auto c = screen_counts();
  if (c.dropped > 0) spdlog::info("RTPS screen: {} malformed datagram(s) dropped over this run", c.dropped);
}

}  // namespace pf::dds

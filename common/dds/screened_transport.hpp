#pragma once
// Every UDPv4 transport of a passiflight participant is wrapped in this one (Fast DDS's chaining
// transport): received datagrams pass screen_rtps() before Fast DDS parses them, sent ones go out
// unchanged. Shared memory is left alone: only processes on the host can write to it.
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <cstdint>
#include <memory>

namespace pf::dds {

struct ScreenedUdpDescriptor final : eprosima::fastdds::rtps::ChainingTransportDescriptor {
  explicit ScreenedUdpDescriptor(std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> udp)
      : ChainingTransportDescriptor(std::move(udp)) {}
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;
};

// Process-wide counts, for logs and tests.
struct ScreenCounts {
  uint64_t dropped = 0;
  uint64_t statistics_cut = 0;
};
ScreenCounts screen_counts();

// Logged by Participant::close(): what was dropped over the process's life, if anything.
void log_screen_summary();

}  // namespace pf::dds

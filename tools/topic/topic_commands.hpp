#pragma once
// pf-topic subcommands. Each joins the domain with readers only (or no endpoint at all, for
// list), so it can attach to a running system without changing its behaviour.
#include <cstdint>
#include <optional>
#include <string>

#include "dds/participant.hpp"

namespace pf::topic {

// The recorder's realtime readers match the writers of both clock modes (best effort where a
// realtime writer is, volatile, deep), so a monitor attached to either stack hears it.
inline constexpr pf::dds::QosSet kMonitorQos = pf::dds::QosSet::RealtimeRecorder;

struct ListOptions {
    std::uint32_t domain = 0;
    double wait_s = 2.0;  // discovery time before printing
};

struct EchoOptions {
    std::uint32_t domain = 0;
    std::string topic;
    bool csv = false;
    std::optional<std::uint64_t> count;  // exit after this many samples (--once = 1)
};

struct HzOptions {
    std::uint32_t domain = 0;
    std::string topic;
    std::size_t window = 10000;          // intervals kept for the statistics
    std::optional<std::uint64_t> count;  // exit after this many reports
};

int run_list(const ListOptions& options);
int run_echo(const EchoOptions& options);
int run_hz(const HzOptions& options);

// Throws std::runtime_error naming the topic and the known ones when `topic` is not passiflight's.
void require_known_topic(const std::string& topic);

}  // namespace pf::topic

#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace pf::bag {

struct PlayOptions {
    std::filesystem::path file;
    double rate = 1.0;              // 2 = twice as fast as recorded
    std::string topics_regex;       // empty = every channel
    double start_offset_s = 0.0;    // skip this much log time from the first played message
    bool loop = false;
    std::uint32_t domain = 0;
    std::optional<std::uint32_t> vehicle;  // rewrite vehicle_id of every sample
    bool lockstep_controller = false;
    std::filesystem::path commands_out;
    double step_timeout_s = 10.0;   // lockstep: give up when the controller stays silent this long
    double match_timeout_s = 30.0;  // lockstep: wait this long for the controller to appear
    int wait_readers = 0;           // timed play: first wait for this many readers on every topic
    bool quiet = false;             // no progress line
};

struct PlayStats {
    std::uint64_t messages = 0;
    double log_span_s = 0.0;  // log time covered by the played messages (last loop)
};

// Real-time play.
PlayStats play_timed(const PlayOptions& options);

// Lockstep replay into a controller; returns the number of steps answered.
std::uint64_t play_lockstep_controller(const PlayOptions& options);

}  // namespace pf::bag

#pragma once

#include <string_view>

namespace pf::dds {

// Fast DDS 2.9 maps each participant's SHM segment by allocating one buffer the size of the whole
// segment and zeroing it. The participant's first real send must reclaim that buffer, and does so
// through the "segment full: invalidate unread buffers" path, which warns "Buffer is being
// invalidated, segment_size may be insufficient". So every participant logs it once, for nothing
// (upstream: eProsima/Fast-DDS#6206). Later occurrences do mean a full segment and stay warnings.

// A participant with an SHM transport was created: one such warning is now expected.
void expect_shm_startup_warning();

// True (and one expected warning used up) if this Fast DDS log entry is one of those.
bool is_expected_shm_startup_warning(std::string_view category, std::string_view message);

}  // namespace pf::dds

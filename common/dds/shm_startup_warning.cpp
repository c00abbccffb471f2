#include "dds/shm_startup_warning.hpp"

#include <atomic>

namespace pf::dds {
namespace {

std::atomic<long> expected{0};

}  // namespace

void expect_shm_startup_warning() { expected.fetch_add(1, std::memory_order_relaxed); }

bool is_expected_shm_startup_warning(std::string_view category, std::string_view message) {
    if (category != "RTPS_TRANSPORT_SHM" ||
        message.find("Buffer is being invalidated, segment_size may be insufficient") == std::string_view::npos) {
        return false;
    }
    long left = expected.load(std::memory_order_relaxed);
    while (left > 0 && !expected.compare_exchange_weak(left, left - 1, std::memory_order_relaxed)) {
    }
    return left > 0;
}

}  // namespace pf::dds

#include <gtest/gtest.h>

#include "dds/participant.hpp"
#include "dds/shm_startup_warning.hpp"
#include "dds_test_support.hpp"

namespace pf::dds::test {
namespace {

constexpr const char* kStartupWarning = "Buffer is being invalidated, segment_size may be insufficient";

// Uses up whatever earlier tests in this process left expected.
void drain_expected() {
    while (is_expected_shm_startup_warning("RTPS_TRANSPORT_SHM", kStartupWarning)) {
    }
}

TEST(ShmStartupWarning, OnePerParticipantIsExpectedAndNoMore) {
    drain_expected();
    EXPECT_FALSE(is_expected_shm_startup_warning("RTPS_TRANSPORT_SHM", kStartupWarning))
        << "without a new participant the warning means a full segment and must stay a warning";
    {
        Participant first(117, "pf-test-shm-warning-1");
        Participant second(117, "pf-test-shm-warning-2");
        EXPECT_FALSE(is_expected_shm_startup_warning("RTPS_TRANSPORT_UDP", kStartupWarning));
        EXPECT_FALSE(is_expected_shm_startup_warning("RTPS_TRANSPORT_SHM", "port queue full"));
        EXPECT_TRUE(is_expected_shm_startup_warning("RTPS_TRANSPORT_SHM", kStartupWarning));
        EXPECT_TRUE(is_expected_shm_startup_warning("RTPS_TRANSPORT_SHM", kStartupWarning));
        EXPECT_FALSE(is_expected_shm_startup_warning("RTPS_TRANSPORT_SHM", kStartupWarning));
    }
}

}  // namespace
}  // namespace pf::dds::test

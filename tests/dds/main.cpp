#include <cstdlib>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
    // These silently turn participants into discovery-server clients or load foreign profiles;
    // tests that need them set them inside a child process.
    ::unsetenv("ROS_DISCOVERY_SERVER");
    ::unsetenv("FASTDDS_ENVIRONMENT_FILE");
    ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    ::unsetenv("PF_DDS_PROFILES");
    ::testing::InitGoogleTest(&argc, argv);
    // Re-executing the binary for death tests keeps DDS threads of the parent out of the child.
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    return RUN_ALL_TESTS();
}

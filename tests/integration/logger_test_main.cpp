#include <cstdlib>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
    // These would turn participants into discovery-server clients or load foreign profiles.
    ::unsetenv("ROS_DISCOVERY_SERVER");
    ::unsetenv("FASTDDS_ENVIRONMENT_FILE");
    ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    ::unsetenv("PF_DDS_PROFILES");
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}

// Profile loading happens once per process, so every case here runs in a child process
// (threadsafe death-test style re-executes the binary).

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "dds/participant.hpp"
#include "dds/profiles.hpp"
#include "dds_test_support.hpp"

namespace pf::dds::test {
namespace {

// Exit code 0 and the message on stderr iff `action` throws DdsError.
template <class Action>
[[noreturn]] void exit_on_dds_error(Action action) {
    try {
        action();
    } catch (const DdsError& e) {
        std::fprintf(stderr, "DdsError: %s\n", e.what());
        std::exit(0);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "other exception: %s\n", e.what());
        std::exit(2);
    }
    std::fprintf(stderr, "no exception\n");
    std::exit(1);
}

TEST_F(DdsTest, RosDiscoveryServerIsRefused) {
    const auto domain = claim_domain(105);
    EXPECT_EXIT(exit_on_dds_error([&] {
                    ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811", 1);
                    Participant participant(domain, "pf-test-ros-ds");
                }),
                ::testing::ExitedWithCode(0), "DdsError: .*ROS_DISCOVERY_SERVER");
}

TEST_F(DdsTest, FastddsEnvironmentFileIsRefused) {
    const auto domain = claim_domain(106);
    EXPECT_EXIT(exit_on_dds_error([&] {
                    ::setenv("FASTDDS_ENVIRONMENT_FILE", "/tmp/fastdds_env.json", 1);
                    Participant participant(domain, "pf-test-env-file");
                }),
                ::testing::ExitedWithCode(0), "DdsError: .*FASTDDS_ENVIRONMENT_FILE");
}

TEST(Profiles, EnsureLoadedRefusesDiscoveryServerEvenWithoutParticipant) {
    EXPECT_EXIT(exit_on_dds_error([] {
                    ::setenv("ROS_DISCOVERY_SERVER", "127.0.0.1:11811", 1);
                    ensure_profiles_loaded();
                }),
                ::testing::ExitedWithCode(0), "DdsError: .*ROS_DISCOVERY_SERVER");
}

TEST(Profiles, MissingFileNamesThePath) {
    EXPECT_EXIT(exit_on_dds_error([] {
                    ::setenv("PF_DDS_PROFILES", "/nonexistent/pf_profiles.xml", 1);
                    ensure_profiles_loaded();
                }),
                ::testing::ExitedWithCode(0), "DdsError: .*/nonexistent/pf_profiles.xml");
}

// Creates one temporary file and removes exactly that file again.
class TempXml {
public:
    explicit TempXml(const std::string& content) {
        char name[] = "/tmp/pf_dds_test_XXXXXX";
        const int fd = ::mkstemp(name);
        EXPECT_GE(fd, 0);
        ::close(fd);
        path_ = name;
        std::ofstream(path_) << content;
    }
    ~TempXml() { std::filesystem::remove(path_); }
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// The file is made (and removed while the exception unwinds) inside the child, which re-runs
// the whole test body under the threadsafe death-test style.
TEST(Profiles, BrokenXmlThrowsNamingTheFile) {
    EXPECT_EXIT(exit_on_dds_error([] {
                    TempXml broken("<?xml version=\"1.0\"?>\n<profiles><participant profile_name=\"x\">\n");
                    ::setenv("PF_DDS_PROFILES", broken.path().c_str(), 1);
                    ensure_profiles_loaded();
                }),
                ::testing::ExitedWithCode(0), "DdsError: .*/tmp/pf_dds_test_.* does not parse");
}

TEST(Profiles, FileWithoutProjectProfileThrows) {
    EXPECT_EXIT(exit_on_dds_error([] {
                    TempXml foreign(
                        "<?xml version=\"1.0\"?>\n"
                        "<profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
                        "  <participant profile_name=\"someone_else\"><rtps/></participant>\n"
                        "</profiles>\n");
                    ::setenv("PF_DDS_PROFILES", foreign.path().c_str(), 1);
                    ensure_profiles_loaded();
                }),
                ::testing::ExitedWithCode(0), "DdsError: .*/tmp/pf_dds_test_.*pf_shm");
}

// FASTRTPS_DEFAULT_PROFILES_FILE naming our own file must not load it twice (duplicate-profile
// errors would make the load fail).
TEST_F(DdsTest, DefaultProfilesEnvPointingAtProjectFileLoadsOnce) {
    const auto domain = claim_domain(107);
    EXPECT_EXIT(
        {
            ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profiles_path().c_str(), 1);
            try {
                Participant participant(domain, "pf-test-env-profiles");
                std::exit(0);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "exception: %s\n", e.what());
                std::exit(1);
            }
        },
        ::testing::ExitedWithCode(0), "");
}

// A foreign default profile file is loaded by Fast DDS too, but our participants still come from
// the project profile.
TEST_F(DdsTest, ForeignDefaultProfilesFileDoesNotReplaceProjectProfile) {
    const auto domain = claim_domain(114);
    EXPECT_EXIT(
        {
            int code = 1;
            {
                TempXml foreign(
                    "<?xml version=\"1.0\"?>\n"
                    "<profiles xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">\n"
                    "  <participant profile_name=\"someone_else\"><rtps/></participant>\n"
                    "</profiles>\n");
                ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", foreign.path().c_str(), 1);
                try {
                    Participant participant(domain, "pf-test-foreign-profiles");
                    code = participant.announced_locators().empty() ? 1 : 0;
                } catch (const std::exception& e) {
                    std::fprintf(stderr, "exception: %s\n", e.what());
                }
            }
            std::exit(code);
        },
        ::testing::ExitedWithCode(0), "");
}

TEST_F(DdsTest, UnknownParticipantProfileThrows) {
    const auto domain = claim_domain(112);
    EXPECT_THROW(Participant(domain, "pf-test-bad-profile", "pf_no_such_profile"), DdsError);
}

}  // namespace
}  // namespace pf::dds::test

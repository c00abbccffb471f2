#include "dds/profiles.hpp"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <system_error>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <spdlog/spdlog.h>

#include "dds/error.hpp"

#ifndef PF_DDS_PROFILES_DEFAULT
#error "PF_DDS_PROFILES_DEFAULT must be defined by the build"
#endif

namespace pf::dds {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;

const char* env_or_null(const char* name) {
    const char* value = std::getenv(name);
    return (value != nullptr && *value != '\0') ? value : nullptr;
}

void refuse_discovery_server_environment() {
    for (const char* name : {"ROS_DISCOVERY_SERVER", "FASTDDS_ENVIRONMENT_FILE"}) {
        if (const char* value = env_or_null(name)) {
            throw DdsError(std::string("environment variable ") + name + "=" + value +
                           " is set; it would turn every participant into a discovery-server "
                           "client, unset it (passiflight uses loopback SIMPLE discovery)");
        }
    }
}

bool same_file(const std::string& a, const std::string& b) {
    std::error_code ec;
    const bool equal = std::filesystem::equivalent(a, b, ec);
    return !ec && equal;
}

}  // namespace

std::string profiles_path() {
    if (const char* path = env_or_null("PF_DDS_PROFILES")) return path;
    return PF_DDS_PROFILES_DEFAULT;
}

void ensure_profiles_loaded() {
    refuse_discovery_server_environment();

    static std::mutex mutex;
    static bool loaded = false;
    std::lock_guard<std::mutex> lock(mutex);
    if (loaded) return;

    const std::string path = profiles_path();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
        throw DdsError("DDS profile file " + path + " does not exist (set PF_DDS_PROFILES)");
    }

    auto* factory = DomainParticipantFactory::get_instance();
    // Fast DDS loads $FASTRTPS_DEFAULT_PROFILES_FILE (and ./DEFAULT_FASTRTPS_PROFILES.xml) lazily
    // on first use; doing it now fixes the order, so our file is never loaded a second time.
    const char* env_file = env_or_null("FASTRTPS_DEFAULT_PROFILES_FILE");
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK) {
        throw DdsError(std::string("cannot load Fast DDS default profiles from ") +
                       (env_file ? env_file : "./DEFAULT_FASTRTPS_PROFILES.xml") +
                       " (FASTRTPS_DEFAULT_PROFILES_FILE)");
    }
    if (env_file != nullptr && same_file(env_file, path)) {
        spdlog::warn("FASTRTPS_DEFAULT_PROFILES_FILE={} is the project profile file; Fast DDS "
                     "loaded it already, not loading it twice",
                     env_file);
    } else {
        if (env_file != nullptr) {
            spdlog::warn("FASTRTPS_DEFAULT_PROFILES_FILE={} is loaded as well, but passiflight "
                         "participants use the project profile file {}",
                         env_file, path);
        }
        if (factory->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
            throw DdsError("DDS profile file " + path +
                           " does not parse (the Fast DDS log names the offending element)");
        }
    }

    eprosima::fastdds::dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(kDefaultParticipantProfile, qos) !=
        ReturnCode_t::RETCODE_OK) {
        throw DdsError("DDS profile file " + path + " has no participant profile '" +
                       kDefaultParticipantProfile + "'");
    }
    loaded = true;
}

}  // namespace pf::dds

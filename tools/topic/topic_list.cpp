#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "dds/participant.hpp"
#include "dds/stop_signal.hpp"
#include "topic/topic_commands.hpp"

namespace pf::topic {

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

struct Endpoint {
    std::string topic;
    std::string type;
};

// Keyed by GUID so an endpoint announced again (QoS change) is counted once, and a removed one
// disappears.
class DiscoveredEndpoints final : public fdds::DomainParticipantListener {
public:
    void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
        using S = rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
        update(writers_, info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(),
               info.status == S::REMOVED_WRITER);
    }
    void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
        using S = rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
        update(readers_, info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(),
               info.status == S::REMOVED_READER);
    }

    struct Row {
        std::string type;
        int writers = 0;
        int readers = 0;
    };
    std::map<std::string, Row> table() const {
        std::lock_guard<std::mutex> lock(mutex_);
        std::map<std::string, Row> out;
        for (const auto& [guid, e] : writers_) {
            out[e.topic].type = e.type;
            ++out[e.topic].writers;
        }
        for (const auto& [guid, e] : readers_) {
            out[e.topic].type = e.type;
            ++out[e.topic].readers;
        }
        return out;
    }

private:
    void update(std::map<rtps::GUID_t, Endpoint>& set, const rtps::GUID_t& guid, std::string topic, std::string type,
                bool removed) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (removed) set.erase(guid);
        else set[guid] = Endpoint{std::move(topic), std::move(type)};
    }
    mutable std::mutex mutex_;
    std::map<rtps::GUID_t, Endpoint> writers_;
    std::map<rtps::GUID_t, Endpoint> readers_;
};

const char* plural(int n, const char* one, const char* many) { return n == 1 ? one : many; }

}  // namespace

int run_list(const ListOptions& options) {
    DiscoveredEndpoints discovered;  // outlives the participant, whose threads call it
    pf::dds::Participant participant(options.domain, "pf-topic");
    participant.native()->set_listener(&discovered);
    pf::dds::StopSignal::wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(options.wait_s)));
    participant.native()->set_listener(nullptr);
    for (const auto& [topic, row] : discovered.table()) {
        std::printf("%s [%s] %d %s, %d %s\n", topic.c_str(), row.type.c_str(), row.writers,
                    plural(row.writers, "writer", "writers"), row.readers, plural(row.readers, "reader", "readers"));
    }
    participant.close();
    return 0;
}

}  // namespace pf::topic

#pragma once
// Writers of already-encoded CDR samples (RawCdrType) on a pf::dds::Participant, with the same
// per-topic QoS profiles (profiles.xml) as the typed writers of the services.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds/participant.hpp"
#include "dds/raw_cdr_type.hpp"

namespace pf::dds {

class RawWriter {
public:
    // False when DDS refused the sample (e.g. bytes larger than the type's bound).
    bool write(const std::uint8_t* data, std::size_t size);
    int matched() const;
    // Blocks until every matched reliable reader acknowledged what was written, or `timeout`.
    bool wait_for_acks(std::chrono::milliseconds timeout);
    const std::string& topic() const { return topic_; }

private:
    friend class RawPublisher;
    std::string topic_;
    eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
    RawCdrSample scratch_;
};

// Owns its own DDS publisher on the participant. Destroy it before the Participant (declare it
// after); if the Participant was closed first, its entities are already gone and this is a no-op.
class RawPublisher {
public:
    explicit RawPublisher(Participant& participant);
    ~RawPublisher();
    RawPublisher(const RawPublisher&) = delete;
    RawPublisher& operator=(const RawPublisher&) = delete;

    // QoS from the data_writer profile named `topic`. Throws DdsError for an unknown topic
    // profile or type name, or when the participant already holds `type_name` as a typed type.
    RawWriter& add_writer(const std::string& topic, const std::string& type_name);

private:
    Participant& participant_;
    eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
    std::vector<eprosima::fastdds::dds::Topic*> topics_;
    std::vector<std::unique_ptr<RawWriter>> writers_;
};

}  // namespace pf::dds

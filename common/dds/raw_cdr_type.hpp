#pragma once
// A DDS type support for samples that are already CDR bytes (encapsulation header included), as
// an MCAP "cdr" channel stores them: writing one puts exactly those bytes on the wire under the
// recorded type name, so a replayed sample is indistinguishable from the original.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace pf::dds {

struct RawCdrSample {
    std::vector<std::uint8_t> bytes;  // encapsulation header (4 bytes) + CDR body
};

class RawCdrType final : public eprosima::fastdds::dds::TopicDataType {
public:
    // `type_name` must be one of the passiflight types (make_generated_type); throws DdsError
    // otherwise, because the instance key of keyed types can only be computed by the real type.
    explicit RawCdrType(const std::string& type_name);

    bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
    std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
    void* createData() override;
    void deleteData(void* data) override;
    // Decodes the bytes with the generated type and asks it for the key, so instances (and thus
    // KEEP_LAST histories per vehicle) are the same as the original writer's.
    bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;

private:
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated_;
};

}  // namespace pf::dds

#pragma once
// A keyless DDS type support that carries a sample's CDR bytes as they are, under any type name:
// what another system's participant (PX4 through the Micro XRCE-DDS Agent) sends or expects,
// read or written without trusting that its layout is the one compiled here. The reader sees the
// exact payload, so a size that does not match the expected layout can be counted instead of
// misread (generated deserialisers read a longer sample's prefix silently and throw on a short one).
#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <vector>

namespace pf::dds {

struct OpaqueSample {
  std::vector<std::uint8_t> bytes;  // encapsulation header (4 bytes) + CDR body, as on the wire
};

class OpaqueType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  // `max_body_bytes`: the largest CDR body accepted (the history's payload size is this + 4).
  OpaqueType(const std::string& type_name, std::uint32_t max_body_bytes);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool = false) override { return false; }
};

}  // namespace pf::dds

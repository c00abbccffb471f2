#include "dds/opaque_type.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace pf::dds {

namespace rtps = eprosima::fastrtps::rtps;

OpaqueType::OpaqueType(const std::string& type_name, std::uint32_t max_body_bytes) {
  setName(type_name.c_str());
  // Room for the RTPS padding a reader's payload may carry after the body (to a multiple of 4).
  m_typeSize = max_body_bytes + 4 + 4;
  m_isGetKeyDefined = false;
}

bool OpaqueType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto& bytes = static_cast<OpaqueSample*>(data)->bytes;
  if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<std::uint32_t>(bytes.size());
  // The encapsulation identifier is big-endian on the wire (RTPS 10.2).
  payload->encapsulation = static_cast<std::uint16_t>((bytes[0] << 8) | bytes[1]);
  return true;
}

bool OpaqueType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto& bytes = static_cast<OpaqueSample*>(data)->bytes;
  bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<std::uint32_t()> OpaqueType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<std::uint32_t>(static_cast<OpaqueSample*>(data)->bytes.size());
  return [size] { return size; };
}

void* OpaqueType::createData() { return new OpaqueSample(); }

void OpaqueType::deleteData(void* data) { delete static_cast<OpaqueSample*>(data); }

}  // namespace pf::dds

#include "dds/raw_cdr_type.hpp"

#include <cstring>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "dds/error.hpp"
#include "dds/topic_types.hpp"

namespace pf::dds {

namespace rtps = eprosima::fastrtps::rtps;

RawCdrType::RawCdrType(const std::string& type_name) : generated_(make_generated_type(type_name)) {
    if (!generated_) throw DdsError("unknown DDS type name '" + type_name + "': not a passiflight type");
    setName(type_name.c_str());
    m_typeSize = generated_->m_typeSize;
    m_isGetKeyDefined = generated_->m_isGetKeyDefined;
}

bool RawCdrType::serialize(void* data, rtps::SerializedPayload_t* payload) {
    const auto& bytes = static_cast<RawCdrSample*>(data)->bytes;
    if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    // The encapsulation identifier is big-endian on the wire (RTPS 10.2).
    payload->encapsulation = static_cast<std::uint16_t>((bytes[0] << 8) | bytes[1]);
    return true;
}

bool RawCdrType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
    auto& bytes = static_cast<RawCdrSample*>(data)->bytes;
    bytes.assign(payload->data, payload->data + payload->length);
    return true;
}

std::function<std::uint32_t()> RawCdrType::getSerializedSizeProvider(void* data) {
    const auto size = static_cast<std::uint32_t>(static_cast<RawCdrSample*>(data)->bytes.size());
    return [size] { return size; };
}

void* RawCdrType::createData() { return new RawCdrSample(); }

void RawCdrType::deleteData(void* data) { delete static_cast<RawCdrSample*>(data); }

bool RawCdrType::getKey(void* data, rtps::InstanceHandle_t* handle, bool force_md5) {
    if (!m_isGetKeyDefined) return false;
    const auto& bytes = static_cast<RawCdrSample*>(data)->bytes;
    rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
    std::memcpy(payload.data, bytes.data(), bytes.size());
    payload.length = static_cast<std::uint32_t>(bytes.size());
    void* decoded = generated_->createData();
    bool ok = generated_->deserialize(&payload, decoded);
    if (ok) ok = generated_->getKey(decoded, handle, force_md5);
    generated_->deleteData(decoded);
    return ok;
}

}  // namespace pf::dds

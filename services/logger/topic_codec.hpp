#pragma once
// Type-erased view of one topic's message type, so the recorder and its sinks handle every topic
// through one interface. Sinks receive a `const void*` that points to the codec's message type.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "logger/csv_format.hpp"

namespace pf::logger {

class TopicCodec {
public:
    virtual ~TopicCodec() = default;
    virtual const std::string& topic() const = 0;
    // DDS type name as registered, e.g. "pf::msg::SimTruth".
    virtual std::string type_name() const = 0;
    virtual const std::vector<std::string>& csv_columns() const = 0;
    // Appends one CSV row (no line end) for `message`.
    virtual void append_csv_row(const void* message, std::string& out) const = 0;
    virtual std::uint32_t vehicle_id(const void* message) const = 0;
    // The sample as CDR bytes with encapsulation header, exactly as on the wire (what an MCAP
    // "cdr" channel stores).
    virtual std::vector<std::uint8_t> serialize_cdr(const void* message) const = 0;
};

template <class PubSubType>
class TypedCodec final : public TopicCodec {
public:
    using Message = typename PubSubType::type;

    explicit TypedCodec(std::string topic)
        : topic_(std::move(topic)), columns_(pf::logger::csv_columns<Message>()) {}

    const std::string& topic() const override { return topic_; }
    std::string type_name() const override { return PubSubType().getName(); }
    const std::vector<std::string>& csv_columns() const override { return columns_; }
    void append_csv_row(const void* message, std::string& out) const override {
        pf::logger::append_csv_row(as_message(message), out);
    }
    std::uint32_t vehicle_id(const void* message) const override {
        return as_message(message).vehicle_id();
    }
    std::vector<std::uint8_t> serialize_cdr(const void* message) const override {
        PubSubType type;
        // serialize() takes a non-const pointer but only reads the sample.
        void* data = const_cast<void*>(message);
        eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
        if (!type.serialize(data, &payload)) {
            throw std::runtime_error("cannot CDR-serialize a sample of " + type_name() + " on " + topic_);
        }
        return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
    }

private:
    static const Message& as_message(const void* message) { return *static_cast<const Message*>(message); }

    std::string topic_;
    std::vector<std::string> columns_;
};

}  // namespace pf::logger

#pragma once
// Type-erased view of one topic's message type, so the recorder and its sinks handle every topic
// through one interface. Sinks receive a `const void*` that points to the codec's message type.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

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
  // "cdr" channel stores), into `out`, whose capacity a recorder keeps from sample to sample.
  // Not for two threads at once on one codec (the recorder serializes a channel's samples
  // under its lock).
  virtual void serialize_cdr_into(const void* message, std::vector<std::uint8_t>& out) const = 0;
  std::vector<std::uint8_t> serialize_cdr(const void* message) const {
    std::vector<std::uint8_t> out;
    serialize_cdr_into(message, out);
    return out;
  }
};

template <class PubSubType>
class TypedCodec final : public TopicCodec {
 public:
  using Message = typename PubSubType::type;

  explicit TypedCodec(std::string topic)
      : topic_(std::move(topic)), columns_(pf::logger::csv_columns<Message>()) {}

  const std::string& topic() const override { return topic_; }
  TypedCodec(const TypedCodec&) = delete;
  TypedCodec& operator=(const TypedCodec&) = delete;

  std::string type_name() const override { return type_.getName(); }
  const std::vector<std::string>& csv_columns() const override { return columns_; }
  void append_csv_row(const void* message, std::string& out) const override {
    pf::logger::append_csv_row(as_message(message), out);
  }
  std::uint32_t vehicle_id(const void* message) const override { return as_message(message).vehicle_id(); }
  void serialize_cdr_into(const void* message, std::vector<std::uint8_t>& out) const override {
    // serialize() takes a non-const pointer but only reads the sample.
    void* data = const_cast<void*>(message);
    // Zeroed first: CDR leaves its alignment padding untouched, and a kept buffer would carry an
    // earlier sample's bytes there (a fresh payload is calloc'ed).
    out.assign(type_.getSerializedSizeProvider(data)(), 0);
    // Serialized straight into `out`: a payload of its own would be an allocation and a copy
    // per sample, on the receive thread the loop's writers wait for.
    struct BorrowedPayload {
      eprosima::fastrtps::rtps::SerializedPayload_t payload;
      ~BorrowedPayload() { payload.data = nullptr; }  // not its memory to free
    } borrowed;
    borrowed.payload.data = out.data();
    borrowed.payload.max_size = static_cast<std::uint32_t>(out.size());
    if (!type_.serialize(data, &borrowed.payload)) {
      throw std::runtime_error("cannot CDR-serialize a sample of " + type_name() + " on " + topic_);
    }
    out.resize(borrowed.payload.length);
  }

 private:
  static const Message& as_message(const void* message) { return *static_cast<const Message*>(message); }

  std::string topic_;
  std::vector<std::string> columns_;
  // Kept: a generated PubSubType allocates a key buffer in its constructor. Its serialize is
  // not reentrant, so one codec serves one caller at a time: the recorder calls its channel's
  // codec under that channel's mutex (Recorder::on_sample).
  mutable PubSubType type_;
};

}  // namespace pf::logger

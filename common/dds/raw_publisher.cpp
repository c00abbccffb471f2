#include "dds/raw_publisher.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include "dds/error.hpp"
#include "dds/profiles.hpp"

namespace pf::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

bool RawWriter::write(const std::uint8_t* data, std::size_t size) {
  scratch_.bytes.assign(data, data + size);
  return writer_ != nullptr && writer_->write(&scratch_);
}

int RawWriter::matched() const {
  fdds::PublicationMatchedStatus status;
  if (writer_ == nullptr || writer_->get_publication_matched_status(status) != ReturnCode_t::RETCODE_OK)
    return 0;
  return status.current_count;
}

bool RawWriter::wait_for_acks(std::chrono::milliseconds timeout) {
  if (writer_ == nullptr) return false;
  eprosima::fastrtps::Duration_t max_wait(static_cast<std::int32_t>(timeout.count() / 1000),
                                          static_cast<std::uint32_t>((timeout.count() % 1000) * 1000000));
  return writer_->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK;
}

RawPublisher::RawPublisher(Participant& participant) : participant_(participant) {
  publisher_ = participant_.native()->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  if (publisher_ == nullptr) throw DdsError("cannot create a DDS publisher for raw CDR writers");
}

RawPublisher::~RawPublisher() {
  fdds::DomainParticipant* native = participant_.native();
  if (native == nullptr) return;  // Participant::close() already deleted everything
  publisher_->delete_contained_entities();
  native->delete_publisher(publisher_);
  for (auto* topic : topics_) native->delete_topic(topic);
}

RawWriter& RawPublisher::add_writer(const std::string& topic_name, const std::string& type_name) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(topic_name, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("unknown topic " + topic_name + ": no data_writer profile of that name in " +
                   profiles_path());
  }
  fdds::DomainParticipant* native = participant_.native();
  fdds::TypeSupport registered = native->find_type(type_name);
  if (registered.empty()) {
    fdds::TypeSupport raw(new RawCdrType(type_name));
    if (native->register_type(raw) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register raw CDR type " + type_name);
    }
  } else if (dynamic_cast<RawCdrType*>(registered.get()) == nullptr) {
    throw DdsError("type " + type_name +
                   " is already registered with its generated support on participant '" +
                   participant_.node_name() + "'; raw writers need a participant of their own");
  }
  fdds::Topic* topic = nullptr;
  if (auto* existing = native->lookup_topicdescription(topic_name)) {
    topic = dynamic_cast<fdds::Topic*>(existing);
    if (topic == nullptr || topic->get_type_name() != type_name) {
      throw DdsError("DDS topic " + topic_name + " already exists with another type than " + type_name);
    }
  } else {
    topic = native->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) throw DdsError("cannot create DDS topic " + topic_name + " of type " + type_name);
    topics_.push_back(topic);
  }
  auto writer = std::make_unique<RawWriter>();
  writer->topic_ = topic_name;
  writer->writer_ = publisher_->create_datawriter(topic, qos);
  if (writer->writer_ == nullptr) {
    throw DdsError("cannot create raw DDS writer for topic " + topic_name +
                   participant_.refusal_reason("publishing"));
  }
  writers_.push_back(std::move(writer));
  return *writers_.back();
}

}  // namespace pf::dds

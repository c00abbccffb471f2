#include "dds/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iterator>
#include <typeinfo>

#include "dds/locators.hpp"
#include "dds/network_setup.hpp"
#include "dds/screened_transport.hpp"
#include "dds/security_check.hpp"
#include "dds/security_setup.hpp"
#include "dds/shm_startup_warning.hpp"
#include "dds/spdp_capture.hpp"
#include "dds/thread_id_cache.hpp"

namespace pf::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace detail {

void MatchCounter::update(int current) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = current;
  }
  changed_.notify_all();
}

int MatchCounter::current() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

bool MatchCounter::wait_for(int n, std::chrono::milliseconds timeout) const {
  // Taking the mutex before notifying means a stop between the predicate check and the
  // wait cannot be lost.
  StopSignal::WakeGuard wake([this] {
    std::lock_guard<std::mutex> lock(mutex_);
    changed_.notify_all();
  });
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return current_ >= n || StopSignal::requested(); });
  return !StopSignal::requested() && current_ >= n;
}

void WriterState::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) {
  matches.update(status.current_count);
}

bool WriterState::write(const void* sample) {
  fdds::DataWriter* w = writer.load();
  // DataWriter::write takes a non-const pointer but only reads the sample.
  const bool ok = w != nullptr && w->write(const_cast<void*>(sample));
  if (ok) written.fetch_add(1, std::memory_order_relaxed);
  return ok;
}

void log_callback_failure(const std::string& topic, const char* what) {
  spdlog::error("reader callback for topic {} failed: {}", topic, what);
}

}  // namespace detail

namespace {

constexpr std::uint32_t kMaxDomain = 232;  // highest domain whose RTPS ports fit in 16 bits

}  // namespace

Participant::Participant(std::uint32_t domain, std::string node_name, std::string profile,
                         std::optional<std::size_t> discovery_server_id)
    : domain_(domain), node_name_(std::move(node_name)), profile_(std::move(profile)) {
  if (domain_ > kMaxDomain) {
    throw DdsError("DDS domain " + std::to_string(domain_) + " out of range 0.." +
                   std::to_string(kMaxDomain));
  }
  ensure_profiles_loaded();
  if (!thread_id_cache_in_effect()) {
    spdlog::debug(
        "syscall(SYS_gettid) is not served by pf_dds's cache: Fast DDS's per-sample "
        "assertions will cost a syscall each");
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile_, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("unknown DDS participant profile '" + profile_ + "' in " + profiles_path());
  }
  qos.name(node_name_);
  const NetworkSetup network = network_setup_from_env();
  if (discovery_server_id) {
    apply_discovery_server_role(network, *discovery_server_id, qos);
  } else {
    apply_network_setup(network, qos);
  }
  if (network.kind != NetworkSetup::Kind::Loopback) spdlog::info("DDS network: {}", describe(network));
  const auto security = security_files_from_env(node_name_);
  if (security) {
    check_security_files(*security);
    apply_security(*security, qos);
    security_identity_ = security->identity;
    spdlog::info("DDS-Security: identity '{}' ({})", security->identity, security->certificate);
  }
  // What arrives over UDP is screened before Fast DDS parses it (see rtps_screen.hpp).
  for (auto& transport : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(transport)) {
      transport = std::make_shared<ScreenedUdpDescriptor>(transport);
    }
  }
  participant_ = factory->create_participant(domain_, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create DDS participant '" + node_name_ + "' on domain " + std::to_string(domain_) +
                   " with profile '" + profile_ + "'" +
                   (security ? std::string(": DDS-Security refused identity '") + security->identity +
                                   "' (the fastdds error above says why)"
                             : std::string()));
  }
  for (const auto& transport : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(transport)) {
      expect_shm_startup_warning();
    }
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create DDS publisher/subscriber for participant '" + node_name_ + "'");
  }
}

Participant::~Participant() { close(); }

void Participant::close() {
  std::lock_guard<std::mutex> lock(close_mutex_);
  if (participant_ == nullptr) return;
  std::vector<fdds::DataWriter*> writers;
  for (auto& endpoint : endpoints_) {
    if (auto* writer_state = dynamic_cast<detail::WriterState*>(endpoint.get())) {
      if (auto* w = writer_state->writer.exchange(nullptr)) writers.push_back(w);
    }
  }
  // After the handles went inert, so no write can land after the counts were taken.
  write_published_counts();
  // A service that ends with the run (lockstep END) would otherwise take its last samples with
  // it: a reliable reader that is behind (a busy recorder) can only be repaired from the
  // writer's history, which deleting the writer destroys. Bounded, so a hung peer cannot keep
  // a stopping process alive.
  const auto linger_until = std::chrono::steady_clock::now() + kCloseLinger;
  for (auto* w : writers) {
    const auto left = std::chrono::duration<double>(linger_until - std::chrono::steady_clock::now()).count();
    if (left <= 0.0) break;
    const auto seconds = static_cast<std::int32_t>(left);
    const auto nanos = static_cast<std::uint32_t>((left - seconds) * 1e9);
    if (w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds, nanos)) !=
        ReturnCode_t::RETCODE_OK) {
      spdlog::warn("closing: {} still unacknowledged by a reader after {} ms; its last samples may be lost",
                   w->get_topic()->get_name(),
                   std::chrono::duration_cast<std::chrono::milliseconds>(kCloseLinger).count());
    }
  }
  // Writers before readers: a reader deleted while a writer of this same process still
  // matches it (a recorder records its own health and acks) makes Fast DDS warn "Automatically
  // unmatching on ~WriterProxy" at every shutdown.
  publisher_->delete_contained_entities();
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  // endpoints_ (the listeners) die only with this object, after every DDS thread stopped.
}

fdds::Topic* Participant::topic_for(const std::string& topic, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string type_name = type.get_type_name();
  if (auto it = topics_.find(topic); it != topics_.end()) {
    if (it->second->get_type_name() != type_name) {
      throw DdsError("DDS topic " + topic + " already has type " + it->second->get_type_name() + ", not " +
                     type_name);
    }
    return it->second;
  }
  if (fdds::TypeSupport registered = participant_->find_type(type_name); !registered.empty()) {
    // Registered by an earlier topic. It must be the same support: an opaque reader handed a
    // generated type's deserialiser (or the reverse) would write one struct into another.
    const auto& a = *registered.get();
    const auto& b = *type.get();
    if (typeid(a) != typeid(b)) {
      throw DdsError("DDS type " + type_name + " is already registered on participant '" + node_name_ +
                     "' with another type support (generated vs opaque); use one kind per type name");
    }
  } else if (participant_->register_type(type) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register DDS type " + type_name);
  }
  fdds::Topic* created = participant_->create_topic(topic, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) {
    throw DdsError("cannot create DDS topic " + topic + " of type " + type_name);
  }
  topics_.emplace(topic, created);
  return created;
}

const char* participant_profile_for(QosSet set) {
  return set == QosSet::Lockstep ? kDefaultParticipantProfile : kUdpParticipantProfile;
}

// The profile is looked up before the topic exists, so an unknown name leaves nothing behind.
std::string qos_profile_name(const std::string& topic, QosSet set) {
  if (set == QosSet::Lockstep) return topic;
  ensure_profiles_loaded();
  const std::string name = (set == QosSet::Realtime ? "realtime:" : "realtime-recorder:") + topic;
  namespace xml = eprosima::fastrtps::xmlparser;
  eprosima::fastrtps::SubscriberAttributes sub;
  eprosima::fastrtps::PublisherAttributes pub;
  const bool exists =
      xml::XMLProfileManager::fillSubscriberAttributes(name, sub, false) == xml::XMLP_ret::XML_OK ||
      xml::XMLProfileManager::fillPublisherAttributes(name, pub, false) == xml::XMLP_ret::XML_OK;
  return exists ? name : topic;
}

std::string Participant::refusal_reason(const char* action) const {
  if (security_identity_.empty()) return " (inconsistent QoS in profile)";
  return ": the DDS-Security permissions of '" + security_identity_ + "' do not allow " + action + " it";
}

fdds::DataWriter* Participant::create_writer(const std::string& name, const std::string& profile,
                                             fdds::TypeSupport type, fdds::DataWriterListener* listener) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("unknown topic " + name + ": no data_writer profile '" + profile + "' in " +
                   profiles_path());
  }
  fdds::Topic* topic = topic_for(name, std::move(type));
  fdds::DataWriter* writer =
      publisher_->create_datawriter(topic, qos, listener, fdds::StatusMask::publication_matched());
  if (writer == nullptr) {
    throw DdsError("cannot create DDS writer for topic " + name + refusal_reason("publishing"));
  }
  return writer;
}

void Participant::create_reader(const std::string& name, const std::string& profile, fdds::TypeSupport type,
                                fdds::DataReaderListener* listener) {
  fdds::DataReaderQos qos;
  if (subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("unknown topic " + name + ": no data_reader profile '" + profile + "' in " +
                   profiles_path());
  }
  fdds::Topic* topic = topic_for(name, std::move(type));
  const auto mask = fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched()
                                                       << fdds::StatusMask::requested_deadline_missed();
  if (subscriber_->create_datareader(topic, qos, listener, mask) == nullptr) {
    throw DdsError("cannot create DDS reader for topic " + name + refusal_reason("reading"));
  }
}

Writer<OpaqueSample> Participant::make_opaque_writer(const std::string& topic, const std::string& type_name,
                                                     std::uint32_t max_body_bytes,
                                                     const std::string& profile) {
  auto state = std::make_shared<detail::WriterState>();
  state->topic = topic;
  state->writer.store(create_writer(
      topic, profile, fdds::TypeSupport(new OpaqueType(type_name, max_body_bytes)), state.get()));
  keep(state);
  return Writer<OpaqueSample>(std::move(state));
}

Reader<OpaqueSample> Participant::make_opaque_reader(const std::string& topic, const std::string& type_name,
                                                     std::uint32_t max_body_bytes, const std::string& profile,
                                                     std::function<void(const OpaqueSample&)> on_sample) {
  auto state = std::make_shared<detail::ReaderState<OpaqueSample>>();
  state->topic = topic;
  state->on_sample = std::move(on_sample);
  create_reader(topic, profile, fdds::TypeSupport(new OpaqueType(type_name, max_body_bytes)), state.get());
  keep(state);
  return Reader<OpaqueSample>(std::move(state));
}

void Participant::keep(std::shared_ptr<detail::EndpointState> state) {
  std::lock_guard<std::mutex> lock(mutex_);
  endpoints_.push_back(std::move(state));
}

std::map<std::string, std::string> Participant::reader_qos_description(const std::string& name) {
  ensure_profiles_loaded();
  namespace xml = eprosima::fastrtps::xmlparser;
  eprosima::fastrtps::SubscriberAttributes attributes;
  if (xml::XMLProfileManager::fillSubscriberAttributes(name, attributes, false) != xml::XMLP_ret::XML_OK) {
    throw DdsError("unknown topic " + name + ": no data_reader profile of that name in " + profiles_path());
  }
  std::map<std::string, std::string> out;
  out["reliability"] =
      attributes.qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
  switch (attributes.qos.m_durability.kind) {
    case fdds::VOLATILE_DURABILITY_QOS:
      out["durability"] = "VOLATILE";
      break;
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS:
      out["durability"] = "TRANSIENT_LOCAL";
      break;
    case fdds::TRANSIENT_DURABILITY_QOS:
      out["durability"] = "TRANSIENT";
      break;
    default:
      out["durability"] = "PERSISTENT";
      break;
  }
  const auto& history = attributes.topic.historyQos;
  out["history_kind"] = history.kind == fdds::KEEP_ALL_HISTORY_QOS ? "KEEP_ALL" : "KEEP_LAST";
  out["history_depth"] = std::to_string(history.depth);
  return out;
}

std::map<std::string, std::uint64_t> Participant::written_counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::uint64_t> counts;
  for (const auto& endpoint : endpoints_) {
    if (auto* writer_state = dynamic_cast<const detail::WriterState*>(endpoint.get())) {
      counts[writer_state->topic] += writer_state->written.load();
    }
  }
  return counts;
}

void Participant::write_published_counts() const {
  const char* run_dir = std::getenv("PF_RUN_DIR");
  if (run_dir == nullptr || *run_dir == '\0') return;
  const auto counts = written_counts();
  if (counts.empty()) return;  // not a publisher
  // Node and topic names are plain identifiers, but escape anyway so the file always parses.
  auto quoted = [](const std::string& text) {
    std::string q = "\"";
    for (char c : text) {
      if (c == '"' || c == '\\') q += '\\';
      if (static_cast<unsigned char>(c) >= 0x20) q += c;
    }
    return q + "\"";
  };
  std::string json = "{\"node\": " + quoted(node_name_) + ", \"topics\": {";
  bool first = true;
  for (const auto& [topic, n] : counts) {
    json += (first ? "" : ", ") + quoted(topic) + ": " + std::to_string(n);
    first = false;
  }
  json += "}}\n";
  const std::string path = std::string(run_dir) + "/published-" + node_name_ + ".json";
  const std::string temporary = path + ".tmp";
  std::FILE* f = std::fopen(temporary.c_str(), "w");
  if (f == nullptr) {
    spdlog::warn("cannot write {}: {}", temporary, std::strerror(errno));
    return;
  }
  const bool ok = std::fwrite(json.data(), 1, json.size(), f) == json.size();
  if (std::fclose(f) != 0 || !ok || std::rename(temporary.c_str(), path.c_str()) != 0) {
    spdlog::warn("cannot write {}: {}", path, std::strerror(errno));
  }
}

std::vector<std::string> Participant::announced_locators() const {
  // Read from the wire rather than from a discovering peer: a receiver drops locators it could
  // not use itself (a whitelisted UDP transport drops foreign addresses, an SHM-capable peer on
  // the same host drops UDP ones), which would hide exactly what this check is for.
  detail::GuidPrefix prefix{};
  const auto& guid_prefix = participant_->guid().guidPrefix;
  std::copy(std::begin(guid_prefix.value), std::end(guid_prefix.value), prefix.begin());
  const detail::SpdpLocators wire = detail::capture_spdp_locators(domain_, prefix, std::chrono::seconds(10));
  std::vector<std::string> out;
  for (const auto* list : {&wire.metatraffic_unicast, &wire.metatraffic_multicast, &wire.default_unicast,
                           &wire.default_multicast}) {
    for (const auto& locator : *list) out.push_back(locator_to_string(locator));
  }
  return out;
}

}  // namespace pf::dds

#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dds/error.hpp"
#include "dds/match_counter.hpp"
#include "dds/opaque_type.hpp"
#include "dds/profiles.hpp"
#include "dds/stop_signal.hpp"

namespace pf::dds {

class Participant;

// Which family of QoS profiles an endpoint takes (common/dds/profiles.xml). Lockstep loses
// nothing: every topic reliable, transient-local and deep. Realtime is what a vehicle expects:
// sensor streams best effort keep-last 1, commands reliable keep-last 1 volatile with a deadline.
// RealtimeRecorder: readers that match the realtime writers but keep a deep history, so a
// recorder records what arrives. A topic without a profile in the chosen family uses its
// lockstep profile (the name of the topic itself).
enum class QosSet { Lockstep, Realtime, RealtimeRecorder };
// "realtime:pf/vehicle/imu" for (pf/vehicle/imu, Realtime); the topic itself for Lockstep.
std::string qos_profile_name(const std::string& topic, QosSet set);
// The participant profile of a clock world: shared memory for lockstep, UDPv4 127.0.0.1 for
// realtime. A realtime process may be killed or stopped mid-flight, and Fast DDS 2.9's SHM
// transport then leaves that reader's port mutex held ("owner died without unlocking?"): every
// writer to the port blocks about 1 s per attempt, the vehicle's loop with it. Over UDP a dead or
// stopped reader costs its writers nothing (measured: the realtime fault tests failed 2 of 2 runs
// with SHM, a stopped controller's cut came after 2.17 s; 2 of 2 passed with UDP).
const char* participant_profile_for(QosSet set);

namespace detail {

// Shared between a handle and its Participant, so a handle that outlives the Participant is
// harmless (write() returns false) instead of dangling.
struct EndpointState {
  virtual ~EndpointState() = default;
  std::string topic;
  MatchCounter matches;
};

class WriterState final : public EndpointState, public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;
  bool write(const void* sample);

  std::atomic<eprosima::fastdds::dds::DataWriter*> writer{nullptr};
  // Samples DDS accepted; what a "nothing lost" check compares a recording against.
  std::atomic<std::uint64_t> written{0};
};

void log_callback_failure(const std::string& topic, const char* what);

template <class T>
class ReaderState final : public EndpointState, public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    // Fast DDS may call this from several receive threads (SHM, UDP) at once; without the
    // lock two of them could take consecutive samples and hand them on in the wrong order.
    // Recursive: a callback that writes can re-enter through intra-process delivery.
    std::lock_guard<std::recursive_mutex> lock(take_mutex_);
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // disposal / unregistration notices carry no data
      // An escaping exception would terminate the process from a DDS thread.
      try {
        if (on_sample_with_info) {
          on_sample_with_info(sample, info);
        } else {
          on_sample(sample);
        }
      } catch (const std::exception& e) {
        log_callback_failure(topic, e.what());
      } catch (...) {
        log_callback_failure(topic, "unknown exception");
      }
    }
  }

  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matches.update(status.current_count);
  }

  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override {
    if (!on_deadline_missed) return;
    try {
      on_deadline_missed();
    } catch (const std::exception& e) {
      log_callback_failure(topic, e.what());
    }
  }

  // Set before the reader is created; only readers whose profile has a deadline call it.
  std::function<void()> on_deadline_missed;

  std::function<void(const T&)> on_sample;
  // Set instead of on_sample by make_reader_with_info (source timestamp etc.).
  std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)> on_sample_with_info;

 private:
  std::recursive_mutex take_mutex_;
};

}  // namespace detail

// Small movable handle; the Participant that made it owns the DDS entity.
template <class T>
class Writer {
 public:
  Writer() = default;

  // False when the handle is empty, its Participant is gone, or DDS refused the sample.
  bool write(const T& sample) { return state_ && state_->write(&sample); }
  // Successful write() calls so far on this writer.
  std::uint64_t written_count() const { return state_ ? state_->written.load() : 0; }
  int matched() const { return state_ ? state_->matches.current() : 0; }
  // True once at least n readers matched; false on timeout or StopSignal::requested().
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const {
    return state_ && state_->matches.wait_for(n, timeout);
  }
  const std::string& topic() const { return state_->topic; }
  explicit operator bool() const { return state_ != nullptr; }

 private:
  friend class Participant;
  explicit Writer(std::shared_ptr<detail::WriterState> state) : state_(std::move(state)) {}
  std::shared_ptr<detail::WriterState> state_;
};

template <class T>
class Reader {
 public:
  Reader() = default;

  int matched() const { return state_ ? state_->matches.current() : 0; }
  // True once at least n writers matched; false on timeout or StopSignal::requested().
  bool wait_for_matched(int n, std::chrono::milliseconds timeout) const {
    return state_ && state_->matches.wait_for(n, timeout);
  }
  const std::string& topic() const { return state_->topic; }
  explicit operator bool() const { return state_ != nullptr; }

 private:
  friend class Participant;
  explicit Reader(std::shared_ptr<detail::ReaderState<T>> state) : state_(std::move(state)) {}
  std::shared_ptr<detail::ReaderState<T>> state_;
};

// One DomainParticipant with one publisher and one subscriber. Owns every topic, writer and
// reader it creates and deletes them (and itself) in its destructor. Reader callbacks run on DDS
// threads until then, so whatever they capture must outlive the Participant.
class Participant {
 public:
  // Loads the project profiles (ensure_profiles_loaded) and creates the participant from
  // `profile`, on the network the environment chooses (network_setup.hpp; loopback by default).
  // With `discovery_server_id`, the participant is that Fast DDS discovery server of the lab
  // network instead of a client (pf-discovery). Throws DdsError on a bad domain (valid: 0..232),
  // profile or environment.
  Participant(std::uint32_t domain, std::string node_name, std::string profile = kDefaultParticipantProfile,
              std::optional<std::size_t> discovery_server_id = std::nullopt);
  ~Participant();
  // Deletes every DDS entity now, so no callback runs after this returns (idempotent). Owners
  // of callback targets call it before those targets are destroyed; handles become inert.
  // Before deleting, waits up to kCloseLinger in all for matched reliable readers to
  // acknowledge every sample written.
  void close();
  static constexpr std::chrono::milliseconds kCloseLinger{3000};
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // QoS comes from the data_writer profile named exactly `topic`; unknown topic -> DdsError.
  template <class PubSubType>
  Writer<typename PubSubType::type> make_writer(const std::string& topic, QosSet qos = QosSet::Lockstep) {
    auto state = std::make_shared<detail::WriterState>();
    state->topic = topic;
    state->writer.store(create_writer(topic, qos_profile_name(topic, qos),
                                      eprosima::fastdds::dds::TypeSupport(new PubSubType()), state.get()));
    keep(state);
    return Writer<typename PubSubType::type>(std::move(state));
  }

  // QoS comes from the data_reader profile named exactly `topic`; unknown topic -> DdsError.
  // `on_sample` runs on a DDS listener thread for every valid sample, in arrival order.
  // `on_deadline_missed` runs on a DDS thread when the profile's deadline passes without a sample.
  template <class PubSubType>
  Reader<typename PubSubType::type> make_reader(
      const std::string& topic, std::function<void(const typename PubSubType::type&)> on_sample,
      QosSet qos = QosSet::Lockstep, std::function<void()> on_deadline_missed = {}) {
    auto state = std::make_shared<detail::ReaderState<typename PubSubType::type>>();
    state->topic = topic;
    state->on_sample = std::move(on_sample);
    state->on_deadline_missed = std::move(on_deadline_missed);
    create_reader(topic, qos_profile_name(topic, qos), eprosima::fastdds::dds::TypeSupport(new PubSubType()),
                  state.get());
    keep(state);
    return Reader<typename PubSubType::type>(std::move(state));
  }

  // Same as make_reader, but the callback also gets the SampleInfo (e.g. source_timestamp).
  template <class PubSubType>
  Reader<typename PubSubType::type> make_reader_with_info(
      const std::string& topic,
      std::function<void(const typename PubSubType::type&, const eprosima::fastdds::dds::SampleInfo&)>
          on_sample,
      QosSet qos = QosSet::Lockstep) {
    auto state = std::make_shared<detail::ReaderState<typename PubSubType::type>>();
    state->topic = topic;
    state->on_sample_with_info = std::move(on_sample);
    create_reader(topic, qos_profile_name(topic, qos), eprosima::fastdds::dds::TypeSupport(new PubSubType()),
                  state.get());
    keep(state);
    return Reader<typename PubSubType::type>(std::move(state));
  }

  // Endpoints on another system's topics (PX4's px4_msgs): the QoS profile is named explicitly,
  // because those topic names carry a vehicle namespace and cannot each have a profile.
  template <class PubSubType>
  Writer<typename PubSubType::type> make_writer_with_profile(const std::string& topic,
                                                             const std::string& profile) {
    auto state = std::make_shared<detail::WriterState>();
    state->topic = topic;
    state->writer.store(
        create_writer(topic, profile, eprosima::fastdds::dds::TypeSupport(new PubSubType()), state.get()));
    keep(state);
    return Writer<typename PubSubType::type>(std::move(state));
  }
  // Samples as bytes under `type_name` (OpaqueType): written as given, read as received.
  Writer<OpaqueSample> make_opaque_writer(const std::string& topic, const std::string& type_name,
                                          std::uint32_t max_body_bytes, const std::string& profile);
  Reader<OpaqueSample> make_opaque_reader(const std::string& topic, const std::string& type_name,
                                          std::uint32_t max_body_bytes, const std::string& profile,
                                          std::function<void(const OpaqueSample&)> on_sample);

  // The data_reader QoS of `topic`'s profile as text, for recordings: keys "reliability"
  // (RELIABLE|BEST_EFFORT), "durability" (VOLATILE|TRANSIENT_LOCAL|TRANSIENT|PERSISTENT),
  // "history_kind" (KEEP_LAST|KEEP_ALL), "history_depth". Loads the profiles if needed, so no
  // participant is required. Unknown topic -> DdsError.
  static std::map<std::string, std::string> reader_qos_description(const std::string& topic);

  // Successful writes per topic over every writer of this participant so far.
  std::map<std::string, std::uint64_t> written_counts() const;

  // Locators this participant announces in SPDP (metatraffic, then default; unicast before
  // multicast), e.g. "UDPv4:127.0.0.1:7412", "SHM:7413", read from one of its announcements
  // on the wire: binds a free SPDP port of the domain on 127.0.0.1 and waits for the next
  // periodic announcement (every 0.5 s; throws DdsError after 10 s). For diagnostics and tests.
  std::vector<std::string> announced_locators() const;

  std::uint32_t domain() const { return domain_; }
  const std::string& node_name() const { return node_name_; }
  // Why Fast DDS refused a writer or reader (`action`: "publishing", "reading"): with DDS-Security
  // on that is the identity's permissions, else the QoS profile.
  std::string refusal_reason(const char* action) const;
  // Escape hatch for what this wrapper does not cover; do not delete what it returns.
  eprosima::fastdds::dds::DomainParticipant* native() const { return participant_; }

 private:
  eprosima::fastdds::dds::Topic* topic_for(const std::string& topic,
                                           eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* create_writer(const std::string& topic, const std::string& profile,
                                                    eprosima::fastdds::dds::TypeSupport type,
                                                    eprosima::fastdds::dds::DataWriterListener* listener);
  void create_reader(const std::string& topic, const std::string& profile,
                     eprosima::fastdds::dds::TypeSupport type,
                     eprosima::fastdds::dds::DataReaderListener* listener);
  void keep(std::shared_ptr<detail::EndpointState> state);
  // $PF_RUN_DIR/published-<node_name>.json with written_counts(); no-op without PF_RUN_DIR.
  void write_published_counts() const;

  std::uint32_t domain_;
  std::string node_name_;
  std::string profile_;
  std::string security_identity_;  // empty without DDS-Security
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  mutable std::mutex mutex_;
  std::mutex close_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::vector<std::shared_ptr<detail::EndpointState>> endpoints_;
};

}  // namespace pf::dds

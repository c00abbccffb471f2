#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "bag_commands.hpp"
#include "logger/csv_sink.hpp"
#include "logger/mcap_sink.hpp"
#include "logger/topic_codec.hpp"
#include "mcap/reader.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::bag {

namespace {

// Decodes one channel's CDR with the generated type and hands it to the logger's own CSV sink,
// so the exported files are byte-for-byte what pf-logger would have written.
class ChannelExporter {
 public:
  virtual ~ChannelExporter() = default;
  virtual void write(const mcap::MessageView& message, std::uint64_t index) = 0;
  virtual void flush() = 0;
};

template <class PubSubType>
class TypedExporter final : public ChannelExporter {
 public:
  TypedExporter(const std::string& topic, const std::filesystem::path& dir)
      : codec_(topic), sink_(dir / logger::csv_file_name(topic), codec_) {}

  void write(const mcap::MessageView& message, std::uint64_t index) override {
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(message.data.size()));
    std::memcpy(payload.data, message.data.data(), message.data.size());
    payload.length = static_cast<std::uint32_t>(message.data.size());
    typename PubSubType::type sample;
    bool ok = false;
    try {
      ok = type_.deserialize(&payload, &sample);
    } catch (const std::exception&) {
      ok = false;  // fastcdr throws on a short buffer
    }
    if (!ok) {
      throw std::runtime_error("cannot decode message " + std::to_string(index) + " of " + codec_.topic() +
                               " as " + codec_.type_name() + " (log time " +
                               std::to_string(message.log_time) + ")");
    }
    sink_.write({&sample, message.log_time, index, message.publish_time});
  }
  void flush() override { sink_.flush(); }

 private:
  PubSubType type_;
  logger::TypedCodec<PubSubType> codec_;
  logger::CsvTopicSink sink_;
};

std::unique_ptr<ChannelExporter> make_exporter(const std::string& type, const std::string& topic,
                                               const std::filesystem::path& dir) {
  using namespace pf::msg;
  if (type == "pf::msg::MocapPose") return std::make_unique<TypedExporter<MocapPosePubSubType>>(topic, dir);
  if (type == "pf::msg::ImuState") return std::make_unique<TypedExporter<ImuStatePubSubType>>(topic, dir);
  if (type == "pf::msg::ActuatorCommand")
    return std::make_unique<TypedExporter<ActuatorCommandPubSubType>>(topic, dir);
  if (type == "pf::msg::ControllerStatus")
    return std::make_unique<TypedExporter<ControllerStatusPubSubType>>(topic, dir);
  if (type == "pf::msg::Setpoint") return std::make_unique<TypedExporter<SetpointPubSubType>>(topic, dir);
  if (type == "pf::msg::SimTruth") return std::make_unique<TypedExporter<SimTruthPubSubType>>(topic, dir);
  if (type == "pf::msg::JoystickRaw")
    return std::make_unique<TypedExporter<JoystickRawPubSubType>>(topic, dir);
  if (type == "pf::msg::NodeHealth") return std::make_unique<TypedExporter<NodeHealthPubSubType>>(topic, dir);
  if (type == "pf::msg::LockstepClock")
    return std::make_unique<TypedExporter<LockstepClockPubSubType>>(topic, dir);
  if (type == "pf::msg::LockstepAck")
    return std::make_unique<TypedExporter<LockstepAckPubSubType>>(topic, dir);
  if (type == "pf::msg::VehicleControl")
    return std::make_unique<TypedExporter<VehicleControlPubSubType>>(topic, dir);
  if (type == "pf::msg::VehicleStatus")
    return std::make_unique<TypedExporter<VehicleStatusPubSubType>>(topic, dir);
  return nullptr;
}

}  // namespace

int run_export(const std::filesystem::path& file, const std::filesystem::path& csv_dir, std::ostream& out) {
  try {
    mcap::Reader reader;
    reader.open(file);
    std::error_code error;
    std::filesystem::create_directories(csv_dir, error);
    if (error || !std::filesystem::is_directory(csv_dir)) {
      throw std::runtime_error("cannot create directory " + csv_dir.string());
    }
    const auto& summary = reader.summary();
    std::map<std::uint16_t, std::unique_ptr<ChannelExporter>> exporters;
    std::map<std::uint16_t, std::uint64_t> counts;
    // A message this build cannot decode is most often one of a type that has changed since
    // it was recorded (LockstepAck gained fields): the recording carries the IDL it was made with.
    std::string this_idl;
    try {
      this_idl = logger::passiflight_idl_text();
    } catch (const std::exception&) {
    }
    std::map<std::uint16_t, bool> other_idl;
    for (const auto& [id, channel] : summary.channels) {
      const auto schema = summary.schemas.find(channel.schema_id);
      const std::string type = schema == summary.schemas.end() ? "" : schema->second.name;
      if (channel.message_encoding != "cdr") {
        std::cerr << "pf-bag export: warning: skipping channel " << id << " (" << channel.topic
                  << "): message encoding '" << channel.message_encoding << "', not cdr\n";
        continue;
      }
      auto exporter = make_exporter(type, channel.topic, csv_dir);
      if (!exporter) {
        std::cerr << "pf-bag export: warning: skipping channel " << id << " (" << channel.topic
                  << "): unknown type '" << type << "'\n";
        continue;
      }
      exporters.emplace(id, std::move(exporter));
      other_idl[id] = !this_idl.empty() && schema != summary.schemas.end() && schema->second.data != this_idl;
    }
    reader.for_each_message([&](const mcap::MessageView& m) {
      auto it = exporters.find(m.channel_id);
      if (it == exporters.end()) return;
      try {
        it->second->write(m, counts[m.channel_id]++);
      } catch (const std::runtime_error& e) {
        if (!other_idl[m.channel_id]) throw;
        throw std::runtime_error(std::string(e.what()) +
                                 ": the recording was made with an IDL other than this build's "
                                 "(another version of passiflight); export it with that version");
      }
    });
    for (auto& [id, exporter] : exporters) exporter->flush();
    std::uint64_t total = 0;
    for (const auto& [id, n] : counts) total += n;
    out << "exported " << total << " messages on " << exporters.size() << " topics to " << csv_dir.string()
        << '\n';
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pf-bag export: " << file.string() << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace pf::bag

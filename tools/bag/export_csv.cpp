#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bag_commands.hpp"
#include "logger/csv_sink.hpp"
#include "logger/mcap_sink.hpp"
#include "logger/recorded_decode.hpp"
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
  TypedExporter(const std::string& topic, const std::filesystem::path& dir, bool with_appended_members)
      : codec_(topic), sink_(dir / logger::csv_file_name(topic), codec_), appended_(with_appended_members) {}

  void write(const mcap::MessageView& message, std::uint64_t index) override {
    typename PubSubType::type sample;
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(message.data.data());
    if (!logger::decode_recorded({bytes, message.data.size()}, appended_, type_, sample)) {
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
  bool appended_;
};

using ExporterFactory = std::function<std::unique_ptr<ChannelExporter>(bool with_appended_members)>;

template <class PubSubType>
ExporterFactory factory_of(const std::string& topic, const std::filesystem::path& dir) {
  return [topic, dir](bool with_appended_members) -> std::unique_ptr<ChannelExporter> {
    return std::make_unique<TypedExporter<PubSubType>>(topic, dir, with_appended_members);
  };
}

// How to export a channel of `type`; empty for a type this build does not know. Nothing is
// created until it is called (an exporter opens its CSV file).
ExporterFactory exporter_for(const std::string& type, const std::string& topic,
                             const std::filesystem::path& dir) {
  using namespace pf::msg;
  if (type == "pf::msg::MocapPose") return factory_of<MocapPosePubSubType>(topic, dir);
  if (type == "pf::msg::ImuState") return factory_of<ImuStatePubSubType>(topic, dir);
  if (type == "pf::msg::ActuatorCommand") return factory_of<ActuatorCommandPubSubType>(topic, dir);
  if (type == "pf::msg::ControllerStatus") return factory_of<ControllerStatusPubSubType>(topic, dir);
  if (type == "pf::msg::Setpoint") return factory_of<SetpointPubSubType>(topic, dir);
  if (type == "pf::msg::SimTruth") return factory_of<SimTruthPubSubType>(topic, dir);
  if (type == "pf::msg::JoystickRaw") return factory_of<JoystickRawPubSubType>(topic, dir);
  if (type == "pf::msg::NodeHealth") return factory_of<NodeHealthPubSubType>(topic, dir);
  if (type == "pf::msg::LockstepClock") return factory_of<LockstepClockPubSubType>(topic, dir);
  if (type == "pf::msg::LockstepAck") return factory_of<LockstepAckPubSubType>(topic, dir);
  if (type == "pf::msg::VehicleControl") return factory_of<VehicleControlPubSubType>(topic, dir);
  if (type == "pf::msg::VehicleStatus") return factory_of<VehicleStatusPubSubType>(topic, dir);
  return {};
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
    // The recording carries the IDL it was made with: a type that only gained members since
    // still decodes (they export as 0); one that changed otherwise is not exported, since its
    // bytes may decode and mean something else.
    std::map<std::uint16_t, bool> appended_since;
    std::vector<std::string> refused;
    for (const auto& [id, channel] : summary.channels) {
      const auto schema = summary.schemas.find(channel.schema_id);
      const std::string type = schema == summary.schemas.end() ? "" : schema->second.name;
      if (channel.message_encoding != "cdr") {
        std::cerr << "pf-bag export: warning: skipping channel " << id << " (" << channel.topic
                  << "): message encoding '" << channel.message_encoding << "', not cdr\n";
        continue;
      }
      const auto make_exporter = exporter_for(type, channel.topic, csv_dir);
      if (!make_exporter) {
        std::cerr << "pf-bag export: warning: skipping channel " << id << " (" << channel.topic
                  << "): unknown type '" << type << "'\n";
        continue;
      }
      const auto appended = schema == summary.schemas.end()
                                ? std::optional<std::vector<std::string>>(std::vector<std::string>{})
                                : logger::members_appended_since(schema->second.data, type);
      if (!appended) {
        std::cerr << "pf-bag export: error: not exporting channel " << id << " (" << channel.topic
                  << "): the recording was made with an IDL other than this build's, in which " << type
                  << " differs from this build's (not only by members at its end); export it with the "
                     "version of passiflight that made it\n";
        refused.push_back(channel.topic);
        continue;
      }
      const bool with_appended = !appended->empty();
      auto exporter = make_exporter(with_appended);
      if (with_appended) {
        std::string names;
        for (const auto& name : *appended) names += (names.empty() ? "" : ", ") + name;
        std::cerr << "pf-bag export: note: " << channel.topic << " was recorded before " << type << " had "
                  << names << "; exported as 0 (or empty) there\n";
      }
      exporters.emplace(id, std::move(exporter));
      appended_since[id] = with_appended;
    }
    reader.for_each_message([&](const mcap::MessageView& m) {
      auto it = exporters.find(m.channel_id);
      if (it == exporters.end()) return;
      try {
        it->second->write(m, counts[m.channel_id]++);
      } catch (const std::runtime_error& e) {
        if (!appended_since[m.channel_id]) throw;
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
    if (!refused.empty()) {
      std::string topics;
      for (const auto& t : refused) topics += (topics.empty() ? "" : ", ") + t;
      throw std::runtime_error("not exported, recorded with another IDL: " + topics);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pf-bag export: " << file.string() << ": " << e.what() << '\n';
    return 1;
  }
}

}  // namespace pf::bag

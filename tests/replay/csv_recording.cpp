#include "csv_recording.hpp"

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "dds/topics.hpp"
#include "logger/csv_format.hpp"
#include "logger/topic_codec.hpp"
#include "mcap/writer.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::replay_test {

namespace {

class Row {
 public:
  Row(const std::map<std::string, std::size_t>& columns, std::vector<std::string> cells, std::string where)
      : columns_(columns), cells_(std::move(cells)), where_(std::move(where)) {}
  const std::string& cell(const std::string& name) const {
    auto it = columns_.find(name);
    if (it == columns_.end() || it->second >= cells_.size())
      throw std::runtime_error(where_ + ": no column " + name);
    return cells_[it->second];
  }
  double real(const std::string& name) const { return std::strtod(cell(name).c_str(), nullptr); }
  unsigned long long whole(const std::string& name) const {
    return std::strtoull(cell(name).c_str(), nullptr, 10);
  }
  std::array<double, 3> vec3(const std::string& name) const {
    return {real(name + "_x"), real(name + "_y"), real(name + "_z")};
  }
  // A sequence column: values joined by ';'.
  std::vector<std::string> list(const std::string& name) const {
    std::vector<std::string> out;
    std::stringstream in(cell(name));
    for (std::string item; std::getline(in, item, ';');) out.push_back(item);
    return out;
  }
  std::array<double, 4> quat(const std::string& name) const {
    return {real(name + "_w"), real(name + "_x"), real(name + "_y"), real(name + "_z")};
  }

 private:
  const std::map<std::string, std::size_t>& columns_;
  std::vector<std::string> cells_;
  std::string where_;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

template <class PubSubType, class Fill>
void add_topic(pf::mcap::Writer& writer, const std::filesystem::path& csv, const char* topic, Fill fill) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error("cannot read " + csv.string());
  std::string line;
  std::getline(in, line);
  std::map<std::string, std::size_t> columns;
  const auto header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) columns[header[i]] = i;
  pf::logger::TypedCodec<PubSubType> codec(topic);
  const auto schema = writer.add_schema(codec.type_name(), "omgidl", "");
  const auto channel = writer.add_channel(schema, topic, "cdr");
  std::uint32_t sequence = 0;
  for (int number = 2; std::getline(in, line); ++number) {
    Row row(columns, split(line), csv.string() + ":" + std::to_string(number));
    typename PubSubType::type message;
    fill(row, message);
    const auto bytes = codec.serialize_cdr(&message);
    writer.write(channel, sequence, sequence, sequence, reinterpret_cast<const std::byte*>(bytes.data()),
                 bytes.size());
    ++sequence;
  }
}

}  // namespace

void mcap_from_logger_csv(const std::filesystem::path& dir, const std::filesystem::path& out) {
  pf::mcap::Writer writer;
  writer.open(out);
  add_topic<pf::msg::SetpointPubSubType>(writer, dir / "pf_setpoint.csv", pf::dds::kSetpoint,
                                         [](const Row& r, auto& m) {
                                           m.vehicle_id(r.whole("vehicle_id"));
                                           m.stamp_ns(r.whole("stamp_ns"));
                                           m.seq(r.whole("seq"));
                                           m.position(r.vec3("position"));
                                           m.velocity(r.vec3("velocity"));
                                           m.yaw(r.real("yaw"));
                                         });
  add_topic<pf::msg::MocapPosePubSubType>(writer, dir / "pf_mocap_pose.csv", pf::dds::kMocapPose,
                                          [](const Row& r, auto& m) {
                                            m.vehicle_id(r.whole("vehicle_id"));
                                            m.stamp_ns(r.whole("stamp_ns"));
                                            m.frame_number(r.whole("frame_number"));
                                            m.tracking_valid(r.whole("tracking_valid") != 0);
                                            m.position(r.vec3("position"));
                                            m.orientation(r.quat("orientation"));
                                            m.velocity(r.vec3("velocity"));
                                          });
  add_topic<pf::msg::ImuStatePubSubType>(writer, dir / "pf_vehicle_imu.csv", pf::dds::kImu,
                                         [](const Row& r, auto& m) {
                                           m.vehicle_id(r.whole("vehicle_id"));
                                           m.stamp_ns(r.whole("stamp_ns"));
                                           m.seq(r.whole("seq"));
                                           m.orientation(r.quat("orientation"));
                                           m.omega_body(r.vec3("omega_body"));
                                           m.accel_body(r.vec3("accel_body"));
                                         });
  add_topic<pf::msg::LockstepClockPubSubType>(
      writer, dir / "pf_lockstep_clock.csv", pf::dds::kLockstepClock, [](const Row& r, auto& m) {
        m.vehicle_id(r.whole("vehicle_id"));
        m.step(r.whole("step"));
        m.stamp_ns(r.whole("stamp_ns"));
        m.phase(static_cast<std::uint8_t>(r.whole("phase")));
        for (const auto& name : r.list("sensors")) m.sensors().emplace_back(name);
        for (const auto& topic : r.list("sensor_topics")) m.sensor_topics().emplace_back(topic);
        for (const auto& n : r.list("published"))
          m.published().push_back(std::strtoull(n.c_str(), nullptr, 10));
      });
  // A volunteer's frame steps have no clock: its acks give their counts.
  add_topic<pf::msg::LockstepAckPubSubType>(
      writer, dir / "pf_lockstep_ack.csv", pf::dds::kLockstepAck, [](const Row& r, auto& m) {
        m.vehicle_id(r.whole("vehicle_id"));
        m.node(r.cell("node"));
        m.step(r.whole("step"));
        m.published_count(r.whole("published_count"));
        m.topic(r.cell("topic"));
        m.next_publish_ns(r.whole("next_publish_ns"));
        m.volunteers(r.whole("volunteers") != 0);
        m.promised_frames(static_cast<std::uint32_t>(r.whole("promised_frames")));
        m.frame_period_ns(r.whole("frame_period_ns"));
      });
  writer.close();
}

}  // namespace pf::replay_test

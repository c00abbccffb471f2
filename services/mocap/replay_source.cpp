#include "mocap/replay_source.hpp"

#include <ctime>
#include <set>
#include <stdexcept>
#include <thread>

#include "bag_play/recorded_channels.hpp"
#include "bag_play/recorded_sample.hpp"
#include "dds/topics.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::mocap {
ReplaySource::ReplaySource(const std::filesystem::path& file, double rate) : rate_(rate) {
  if (!(rate > 0.0)) throw std::invalid_argument("replay: rate must be positive");
  pf::mcap::Reader reader;
  bag::open_recording(reader, file);
  const auto channels = bag::recorded_channels(file, reader.summary());
  reader.for_each_message([&](const pf::mcap::MessageView& m) {
    const auto it = channels.find(m.channel_id);
    if (it == channels.end() || it->second.topic != dds::kMocapPose) return;
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(m.data.data());
    const pf::msg::MocapPose p = bag::decode_channel_sample<pf::msg::MocapPosePubSubType>(
        {bytes, m.data.size()}, it->second,
        file.string() + ": pf/mocap/pose message " + std::to_string(m.sequence));
    mocap_source::RigidBody b;
    b.name = "vehicle" + std::to_string(p.vehicle_id());
    b.id = static_cast<int32_t>(p.vehicle_id());
    b.tracked = p.tracking_valid();
    b.position = {p.position()[0], p.position()[1], p.position()[2]};
    b.orientation =
        Eigen::Quaterniond(p.orientation()[0], p.orientation()[1], p.orientation()[2], p.orientation()[3]);
    b.velocity = Eigen::Vector3d(p.velocity()[0], p.velocity()[1], p.velocity()[2]);
    Recorded r{m.log_time, {}};
    r.frame.frame_number = poses_.size() + 1;
    r.frame.bodies.push_back(b);
    poses_.push_back(std::move(r));
  });
  if (poses_.empty()) throw std::runtime_error(file.string() + ": no pf/mocap/pose message to replay");
}

bool ReplaySource::open(std::string*) {
  next_ = 0;
  start_ = std::chrono::steady_clock::now();
  return true;
}

std::vector<std::string> ReplaySource::announced_bodies() const {
  std::set<std::string> names;
  for (const auto& r : poses_) names.insert(r.frame.bodies.front().name);
  return {names.begin(), names.end()};
}

std::optional<mocap_source::Frame> ReplaySource::next(std::chrono::milliseconds timeout) {
  if (next_ >= poses_.size()) {
    std::this_thread::sleep_for(timeout);  // the recording is over: silence, as a system that stopped
    return std::nullopt;
  }
  const double offset_s =
      static_cast<double>(poses_[next_].log_time_ns - poses_.front().log_time_ns) * 1e-9 / rate_;
  const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(offset_s));
  if (due - std::chrono::steady_clock::now() > timeout) {
    std::this_thread::sleep_for(timeout);
    return std::nullopt;
  }
  std::this_thread::sleep_until(due);
  mocap_source::Frame f = poses_[next_++].frame;
  f.received_ns = f.capture_ns = mocap_source::realtime_now_ns();
  ++served_;
  return f;
}

std::string ReplaySource::stats() const {
  return std::to_string(served_) + " of " + std::to_string(poses_.size()) + " recorded poses served";
}

}  // namespace pf::mocap

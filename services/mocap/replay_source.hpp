#pragma once
// `type: replay`: the poses of an MCAP recording (pf/mocap/pose, as pf-logger wrote them) served
// again as frames, paced by their recorded log times. Bodies are named vehicle<ID> after the
// recorded vehicle; the poses are already ENU (axes z-up) and carry their velocity.
#include <filesystem>
#include <string>
#include <vector>

#include "mocap_source/source.hpp"

namespace pf::mocap {

class ReplaySource final : public mocap_source::MocapSource {
 public:
  // Reads the whole recording at once; throws std::runtime_error naming the file if it cannot be
  // read or holds no pf/mocap/pose message.
  ReplaySource(const std::filesystem::path& file, double rate);
  const char* type() const override { return "replay"; }
  mocap_source::Capabilities capabilities() const override { return {true, false, true}; }
  bool open(std::string* why) override;
  std::optional<mocap_source::Frame> next(std::chrono::milliseconds timeout) override;
  std::vector<std::string> announced_bodies() const override;
  std::string stats() const override;

 private:
  struct Recorded {
    uint64_t log_time_ns;
    mocap_source::Frame frame;  // one pose
  };
  std::vector<Recorded> poses_;
  double rate_;
  std::size_t next_ = 0;
  std::chrono::steady_clock::time_point start_;
  uint64_t served_ = 0;
};

}  // namespace pf::mocap

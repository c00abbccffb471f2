#pragma once
// A motion-capture system behind pf::mocap_source::MocapSource (mock, natnet, vrpn), realtime:
// frames go through the FrameProcessor (body map, axes, velocity, order) and out as poses. The
// connection is retried on loss; health carries each body's rate and latency.
#include <memory>

#include "dds/app.hpp"
#include "mocap/mocap_backend.hpp"
#include "mocap/mocap_config.hpp"
#include "mocap_source/frame_processor.hpp"
#include "mocap_source/source.hpp"

namespace pf::mocap {

class SourceBackend final : public MocapBackend {
 public:
  SourceBackend(std::unique_ptr<mocap_source::MocapSource> source, const MocapConfig& config,
                dds::HealthPublisher& health);
  const char* name() const override { return source_->type(); }
  int run(PoseSink& sink) override;

 private:
  bool connect();
  void report(bool force);
  void publish_stale(PoseSink& sink, uint64_t now_ns);

  std::unique_ptr<mocap_source::MocapSource> source_;
  MocapConfig config_;
  dds::HealthPublisher& health_;
  mocap_source::FrameProcessor processor_;
  std::string open_error_logged_;
  std::map<std::string, uint64_t> last_seen_ns_;  // per mapped body, CLOCK_REALTIME
  std::map<std::string, bool> stale_logged_;
  uint64_t last_report_ns_ = 0;
  uint64_t last_frame_ns_ = 0;
  bool silent_logged_ = false;
};

// The body map of `config`, or for an empty one a single body named "vehicle<ID>" for `vehicle`.
std::vector<mocap_source::BodyBinding> body_map(const MocapConfig& config, uint32_t vehicle);

}  // namespace pf::mocap

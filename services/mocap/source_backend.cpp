#include "mocap/source_backend.hpp"

#include <spdlog/spdlog.h>

#include <sstream>

#include "support/msg_convert.hpp"

namespace pf::mocap {
namespace {
constexpr uint64_t kReportPeriodNs = 1'000'000'000;
std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "(none)" : out;
}
}  // namespace

std::vector<mocap_source::BodyBinding> body_map(const MocapConfig& config, uint32_t vehicle) {
  if (!config.bodies.empty()) return config.bodies;
  return {{"vehicle" + std::to_string(vehicle), vehicle}};
}

SourceBackend::SourceBackend(std::unique_ptr<mocap_source::MocapSource> source, const MocapConfig& config,
                             dds::HealthPublisher& health)
    : source_(std::move(source)),
      config_(config),
      health_(health),
      processor_({config.bodies, mocap_source::parse_up_axis(config.axes), config.velocity_cutoff_hz}) {}

bool SourceBackend::connect() {
  std::string why;
  if (!source_->open(&why)) {
    if (why != open_error_logged_) {
      spdlog::warn("{}: cannot connect: {}; retrying every {:.1f} s", source_->type(), why,
                   config_.reconnect_period_s);
      health_.set(pf::msg::HEALTH_DEGRADED, std::string(source_->type()) + ": " + why);
      open_error_logged_ = why;
    }
    return false;
  }
  open_error_logged_.clear();
  const auto announced = source_->announced_bodies();
  spdlog::info("{}: connected; bodies announced: {}", source_->type(), join(announced));
  if (!announced.empty()) {
    const auto missing = processor_.missing_from(announced);
    // Said at connect, with the names the system has: a typo in the map is found at once.
    if (!missing.empty()) {
      spdlog::warn("{}: the body map names {} which the server does not have (it has: {})", source_->type(),
                   join(missing), join(announced));
    }
  }
  health_.set(pf::msg::HEALTH_READY, std::string(source_->type()) + ": connected");
  return true;
}

void SourceBackend::report(bool force) {
  const uint64_t now = service::wall_clock_ns();
  if (!force && now < last_report_ns_ + kReportPeriodNs) return;
  last_report_ns_ = now;
  std::ostringstream detail;
  detail.precision(3);
  for (const auto& [name, st] : processor_.stats()) {
    detail << name << " " << st.rate_hz << " Hz";
    if (st.latency_s) detail << " " << *st.latency_s * 1e3 << " ms";
    if (st.untracked) detail << " untracked " << st.untracked;
    detail << "; ";
  }
  detail << source_->stats();
  if (processor_.duplicates() || processor_.out_of_order())
    detail << "; dropped " << processor_.duplicates() << " dup, " << processor_.out_of_order() << " late";
  health_.set(silent_logged_ ? pf::msg::HEALTH_DEGRADED : pf::msg::HEALTH_READY, detail.str());
}

void SourceBackend::publish_stale(PoseSink& sink, uint64_t now_ns) {
  const auto stale_ns = static_cast<uint64_t>(config_.stale_after_s * 1e9);
  for (const auto& b : config_.bodies) {
    const uint64_t seen = last_seen_ns_[b.name];
    if (seen == 0 || now_ns < seen + stale_ns) continue;
    if (!stale_logged_[b.name]) {
      spdlog::warn("{}: body '{}' missing from the frames for {:.3f} s: published untracked", source_->type(),
                   b.name, (now_ns - seen) * 1e-9);
      stale_logged_[b.name] = true;
    }
    MocapSample s;
    s.vehicle_id = b.vehicle_id;
    s.stamp_ns = now_ns;
    s.tracking_valid = false;
    sink.publish(s);
  }
}

int SourceBackend::run(PoseSink& sink) {
  const auto retry = std::chrono::milliseconds(static_cast<int64_t>(config_.reconnect_period_s * 1e3));
  while (!dds::StopSignal::requested()) {
    if (!connect()) {
      if (dds::StopSignal::wait_for(retry)) break;
      continue;
    }
    const uint64_t connected_ns = service::wall_clock_ns();
    const auto reconnect_ns = static_cast<uint64_t>(config_.reconnect_period_s * 1e9);
    while (!dds::StopSignal::requested()) {
      auto frame = source_->next(std::chrono::milliseconds(20));
      const uint64_t now = service::wall_clock_ns();
      if (!frame) {
        // Silent past the reconnect period: handshake again (a restarted server forgets its clients).
        if (now >
            std::max(last_frame_ns_, connected_ns) + std::max(reconnect_ns, kReportPeriodNs) + reconnect_ns) {
          report(true);
          break;
        }
        // The whole system went quiet: nothing to publish, the controller's pose timeout takes it.
        if (last_frame_ns_ && now > last_frame_ns_ + kReportPeriodNs && !silent_logged_) {
          spdlog::warn("{}: no frame for {:.1f} s", source_->type(), (now - last_frame_ns_) * 1e-9);
          silent_logged_ = true;
          report(true);
        }
        report(false);
        continue;
      }
      if (silent_logged_) spdlog::info("{}: frames again", source_->type());
      silent_logged_ = false;
      last_frame_ns_ = now;
      for (const auto& pose : processor_.process(*frame)) {
        last_seen_ns_[pose.name] = now;
        if (stale_logged_[pose.name] && pose.tracked) {
          spdlog::info("{}: body '{}' back", source_->type(), pose.name);
          stale_logged_[pose.name] = false;
        }
        MocapSample s;
        s.vehicle_id = pose.vehicle_id;
        s.stamp_ns = pose.stamp_ns;
        s.frame_number = pose.frame_number;
        s.tracking_valid = pose.tracked;
        s.position = pose.position;
        s.orientation = pose.orientation;
        s.velocity = pose.velocity;
        sink.publish(s);
      }
      publish_stale(sink, now);
      report(false);
    }
  }
  spdlog::info("{}: stopped; {}", source_->type(), source_->stats());
  return 0;
}

}  // namespace pf::mocap

#include "mocap_source/mock_source.hpp"

#include <ctime>
#include <stdexcept>
#include <thread>

namespace pf::mocap_source {
MockSource::MockSource(std::vector<RigidBody> bodies, double rate_hz) : bodies_(std::move(bodies)) {
  if (!(rate_hz > 0.0 && rate_hz <= 10000.0))
    throw std::invalid_argument("mock: rate_hz must be in (0, 10000]");
  period_ = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
}

bool MockSource::open(std::string*) {
  next_ = std::chrono::steady_clock::now();
  return true;
}

std::vector<std::string> MockSource::announced_bodies() const {
  std::vector<std::string> names;
  for (const auto& b : bodies_) names.push_back(b.name);
  return names;
}

std::optional<Frame> MockSource::next(std::chrono::milliseconds timeout) {
  const auto now = std::chrono::steady_clock::now();
  if (next_ - now > timeout) {
    std::this_thread::sleep_for(timeout);
    return std::nullopt;
  }
  std::this_thread::sleep_until(next_);
  next_ += period_;
  if (std::chrono::steady_clock::now() - next_ > period_) next_ = std::chrono::steady_clock::now() + period_;
  Frame f;
  f.frame_number = ++frame_;
  f.received_ns = f.capture_ns = realtime_now_ns();
  f.bodies = bodies_;
  return f;
}

std::string MockSource::stats() const { return std::to_string(frame_) + " frames"; }

}  // namespace pf::mocap_source

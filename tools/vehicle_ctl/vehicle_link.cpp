#include "vehicle_ctl/vehicle_link.hpp"

#include <time.h>

#include <algorithm>
#include <fastdds/dds/log/Log.hpp>

namespace pf::vehicle_ctl {
namespace {

uint64_t realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
}

std::chrono::milliseconds until(Clock::time_point deadline) {
  return std::max(std::chrono::milliseconds(0),
                  std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
}

}  // namespace

VehicleLink::VehicleLink(uint32_t domain, uint32_t vehicle, bool with_control_writer)
    : vehicle_(vehicle), participant_(domain, "pf-vehicle-ctl") {
  // Realtime reader profiles: they match the vehicle's writers in both clock modes.
  status_reader_ = participant_.make_reader<pf::msg::VehicleStatusPubSubType>(
      pf::dds::kVehicleStatus,
      [this](const pf::msg::VehicleStatus& s) {
        if (s.vehicle_id() != vehicle_) return;
        {
          std::lock_guard lock(mutex_);
          latest_.vehicle = s;
          ++latest_.vehicle_count;
          ++latest_.updates;
        }
        cv_.notify_all();
      },
      pf::dds::QosSet::Realtime);
  controller_reader_ = participant_.make_reader<pf::msg::ControllerStatusPubSubType>(
      pf::dds::kControllerStatus,
      [this](const pf::msg::ControllerStatus& s) {
        if (s.vehicle_id() != vehicle_) return;
        {
          std::lock_guard lock(mutex_);
          latest_.controller = s;
          ++latest_.updates;
        }
        cv_.notify_all();
      },
      pf::dds::QosSet::Realtime);
  if (with_control_writer) {
    control_writer_ = participant_.make_writer<pf::msg::VehicleControlPubSubType>(pf::dds::kVehicleControl);
  }
  request_.vehicle_id(vehicle_);
}

VehicleLink::~VehicleLink() {
  // The answer is printed by now. The vehicle and the controller keep sending statuses until they
  // notice this participant is gone, and Fast DDS warns about each one that reaches a deleted
  // reader: noise at the end of every arm.log, so only errors are shown from here on.
  eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Kind::Error);
  participant_.close();
}

VehicleLink::Snapshot VehicleLink::snapshot() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

bool VehicleLink::wait_update(uint64_t updates, Clock::time_point deadline) const {
  pf::dds::StopSignal::WakeGuard wake([this] {
    std::lock_guard lock(mutex_);
    cv_.notify_all();
  });
  std::unique_lock lock(mutex_);
  return cv_.wait_until(lock, deadline, [&] {
    return latest_.updates > updates || pf::dds::StopSignal::requested();
  }) && latest_.updates > updates;
}

bool VehicleLink::wait_vehicle(Clock::time_point deadline) const {
  pf::dds::StopSignal::WakeGuard wake([this] {
    std::lock_guard lock(mutex_);
    cv_.notify_all();
  });
  std::unique_lock lock(mutex_);
  return cv_.wait_until(lock, deadline, [&] {
    return latest_.vehicle_count > 0 || pf::dds::StopSignal::requested();
  }) && latest_.vehicle_count > 0;
}

bool VehicleLink::wait_control_readers(int n, Clock::time_point deadline) const {
  return control_writer_.wait_for_matched(n, until(deadline));
}

bool VehicleLink::send(Action action, const std::string& sender, bool new_request) {
  if (new_request || requests_ == 0) {
    request_.seq(++requests_);
    request_.stamp_ns(realtime_ns());
    request_.action(control_code(action));
    request_.sender(sender.substr(0, 64));
  }
  return control_writer_.write(request_);
}

}  // namespace pf::vehicle_ctl

#pragma once
// pf-vehicle-ctl's DDS side: one participant (through pf::dds::Participant, so the loopback
// profile holds) with readers of pf/vehicle/status and pf/controller/status for one vehicle
// and, for the subcommands that need it, a writer of pf/vehicle/control.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "dds/app.hpp"
#include "vehicle_ctl/vehicle_ctl.hpp"

namespace pf::vehicle_ctl {

using Clock = std::chrono::steady_clock;

class VehicleLink {
 public:
  VehicleLink(uint32_t domain, uint32_t vehicle, bool with_control_writer);
  // Reader callbacks capture this object: no callback may run once its members are gone.
  ~VehicleLink();
  VehicleLink(const VehicleLink&) = delete;
  VehicleLink& operator=(const VehicleLink&) = delete;

  struct Snapshot {
    std::optional<pf::msg::VehicleStatus> vehicle;
    std::optional<pf::msg::ControllerStatus> controller;
    uint64_t vehicle_count = 0;  // vehicle statuses heard so far
    uint64_t updates = 0;        // statuses of either kind heard so far
  };
  Snapshot snapshot() const;

  // Sleep until a status of either kind beyond `updates` arrives, `deadline` passes or a stop
  // is requested; returns whether one arrived.
  bool wait_update(uint64_t updates, Clock::time_point deadline) const;
  // Until the first vehicle status; false at the deadline or on a stop request.
  bool wait_vehicle(Clock::time_point deadline) const;

  // Readers of pf/vehicle/control that matched the writer (the vehicle, the controller, a recorder).
  int control_readers() const { return control_writer_.matched(); }
  bool wait_control_readers(int n, Clock::time_point deadline) const;
  // Writes one VehicleControl; repeated sends of one request keep its seq and stamp.
  bool send(Action action, const std::string& sender, bool new_request);

 private:
  uint32_t vehicle_;
  pf::dds::Participant participant_;
  pf::dds::Reader<pf::msg::VehicleStatus> status_reader_;
  pf::dds::Reader<pf::msg::ControllerStatus> controller_reader_;
  pf::dds::Writer<pf::msg::VehicleControl> control_writer_;

  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  Snapshot latest_;
  pf::msg::VehicleControl request_;
  uint64_t requests_ = 0;
};

}  // namespace pf::vehicle_ctl

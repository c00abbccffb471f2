#pragma once
// pf-px4-bridge's DDS shell: passiflight's vehicle topics on one side, PX4's uXRCE-DDS topics on
// the other, the PX4 vehicle backend (common/px4) in between. Realtime only: PX4 has its own clock.
#include <atomic>
#include <map>
#include <mutex>

#include "dds/app.hpp"
#include "px4/offboard_supervisor.hpp"
#include "px4/px4_vehicle.hpp"
#include "px4/release.hpp"
#include "px4/state_conversion.hpp"
#include "px4_bridge/bridge_config.hpp"
#include "px4_msgsPubSubTypes.h"

namespace pf::px4_bridge {

class Px4BridgeNode {
 public:
  Px4BridgeNode(const BridgeConfig& config, const dds::CommonOptions& common);
  ~Px4BridgeNode() { participant_.close(); }
  int run();

 private:
  void on_command(const pf::msg::ActuatorCommand& command);
  void on_control(const pf::msg::VehicleControl& control);
  void on_pose(const pf::msg::MocapPose& pose);
  void on_px4_status(const dds::OpaqueSample& sample);
  void on_px4_ack(const dds::OpaqueSample& sample);
  void on_px4_odometry(const dds::OpaqueSample& sample);
  // Runs with the vehicle base's lock held (Px4Vehicle::apply).
  void publish_setpoint(const px4::NormalisedSetpoint& setpoint);
  void send_heartbeat(uint64_t now_ns);
  void send_command(const px4::Px4Command& command, uint64_t now_ns);
  void publish_status(uint64_t now_ns, bool force);
  void handle_events(uint64_t now_ns);
  // A sample that is not the release's layout: counted and reported (rate limited), never read.
  void layout_mismatch(const std::string& topic, const std::string& what);
  void report_mismatches(uint64_t now_ns);
  std::string topic_in(const std::string& uorb) const;
  std::string topic_out(const std::string& uorb) const;
  uint32_t body_bytes(const std::string& type) const;

  BridgeConfig config_;
  dds::CommonOptions common_;
  const px4::Release& release_;
  px4::OffboardSupervisor supervisor_;
  px4::Px4Vehicle vehicle_;
  px4::OdometryToImu odometry_to_imu_;
  dds::Participant participant_;
  dds::HealthPublisher health_;

  dds::Writer<px4_msgs::msg::dds_::OffboardControlMode_> heartbeat_writer_;
  dds::Writer<px4_msgs::msg::dds_::VehicleThrustSetpoint_> thrust_writer_;
  dds::Writer<px4_msgs::msg::dds_::VehicleTorqueSetpoint_> torque_writer_;
  dds::Writer<px4_msgs::msg::dds_::VehicleCommand_> command_writer_;
  // Opaque, because the same type name is read from PX4 as bytes (vehicle_odometry): a
  // participant holds one type support per name.
  dds::Writer<dds::OpaqueSample> visual_odometry_writer_;
  dds::Reader<dds::OpaqueSample> status_reader_;
  dds::Reader<dds::OpaqueSample> ack_reader_;
  dds::Reader<dds::OpaqueSample> odometry_reader_;

  dds::Writer<pf::msg::ImuState> imu_writer_;
  dds::Writer<pf::msg::VehicleStatus> status_writer_;
  dds::Reader<pf::msg::ActuatorCommand> command_reader_;
  dds::Reader<pf::msg::VehicleControl> control_reader_;
  dds::Reader<pf::msg::MocapPose> pose_reader_;

  std::atomic<uint64_t> command_state_stamp_ns_{0};  // of the command being submitted
  std::atomic<uint64_t> setpoints_published_{0};
  std::atomic<uint64_t> setpoints_withheld_{0};  // applied by the base while PX4 was not in OFFBOARD
  std::atomic<uint64_t> imu_published_{0};
  std::atomic<uint64_t> visual_odometry_sent_{0};
  std::atomic<uint64_t> last_visual_odometry_ns_{0};
  std::mutex odometry_mutex_;  // odometry_to_imu_ keeps the previous velocity
  std::mutex mismatch_mutex_;
  struct Mismatch {
    uint64_t count = 0;
    uint64_t reported = 0;
    std::string last;
  };
  std::map<std::string, Mismatch> mismatches_;
  uint64_t last_mismatch_report_ns_ = 0;
  uint64_t stale_cuts_seen_ = 0;
  uint64_t last_status_version_ = UINT64_MAX;
  uint64_t last_status_ns_ = 0;
  bool status_due_ = false;
  std::string health_detail_;
};

}  // namespace pf::px4_bridge

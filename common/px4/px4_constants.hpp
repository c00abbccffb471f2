#pragma once
// PX4 numbers pf-px4-bridge speaks, from px4_msgs release/1.15 (VehicleStatus.msg,
// VehicleCommand.msg, VehicleCommandAck.msg, VehicleOdometry.msg). They have not changed
// between 1.14 and 1.18.
#include <cstdint>

namespace pf::px4 {

inline constexpr uint8_t kArmingStateDisarmed = 1;
inline constexpr uint8_t kArmingStateArmed = 2;

inline constexpr uint8_t kNavStateAutoLoiter = 4;
inline constexpr uint8_t kNavStateTermination = 13;
inline constexpr uint8_t kNavStateOffboard = 14;
inline constexpr uint8_t kNavStateAutoLand = 18;

inline constexpr uint32_t kCmdNavLand = 21;
inline constexpr uint32_t kCmdDoSetMode = 176;
inline constexpr uint32_t kCmdDoFlightTermination = 185;
inline constexpr uint32_t kCmdComponentArmDisarm = 400;
inline constexpr uint32_t kCmdSetNavState = 100001;
inline constexpr float kModeFlagCustomModeEnabled = 1.0f;  // DO_SET_MODE param1
inline constexpr float kCustomMainModeOffboard = 6.0f;     // DO_SET_MODE param2
inline constexpr float kForceDisarmMagic = 21196.0f;       // ARM_DISARM param2: disarm even in the air

inline constexpr uint8_t kResultAccepted = 0;
inline constexpr uint8_t kResultTemporarilyRejected = 1;
inline constexpr uint8_t kResultDenied = 2;
inline constexpr uint8_t kResultUnsupported = 3;
inline constexpr uint8_t kResultFailed = 4;
inline constexpr uint8_t kResultInProgress = 5;
inline constexpr uint8_t kResultCancelled = 6;

inline constexpr uint8_t kPoseFrameNed = 1;
inline constexpr uint8_t kVelocityFrameNed = 1;

const char* nav_state_name(uint8_t nav_state);
const char* ack_result_name(uint8_t result);
const char* command_name(uint32_t command);

}  // namespace pf::px4

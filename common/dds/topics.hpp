#pragma once

// Topic names of the passiflight contract (idl/passiflight.idl). Each name is also the name of
// the data_writer / data_reader profile in common/dds/profiles.xml that carries its QoS.
namespace pf::dds {

inline constexpr const char* kMocapPose = "pf/mocap/pose";
inline constexpr const char* kImu = "pf/vehicle/imu";
inline constexpr const char* kCommand = "pf/vehicle/command";
inline constexpr const char* kControllerStatus = "pf/controller/status";
inline constexpr const char* kSetpoint = "pf/setpoint";
inline constexpr const char* kVehicleControl = "pf/vehicle/control";
inline constexpr const char* kVehicleStatus = "pf/vehicle/status";
inline constexpr const char* kSimTruth = "pf/sim/truth";
inline constexpr const char* kJoystickRaw = "pf/joystick/raw";
inline constexpr const char* kHealth = "pf/health";
inline constexpr const char* kLockstepClock = "pf/lockstep/clock";
inline constexpr const char* kLockstepAck = "pf/lockstep/ack";
// Lockstep only: the truth of each step some lockstep sensor answers (asked, or volunteering at
// its lookahead), the same samples as on kSimTruth. A sensor that measures only at the steps it
// publishes at reads this one and is not woken at the others (4 of 5 lab steps for a 100 Hz
// mocap). A copy, so not in kAllTopics: the recorder records kSimTruth.
inline constexpr const char* kLockstepTruth = "pf/lockstep/truth";

inline constexpr const char* kAllTopics[] = {
    kMocapPose,   kImu,    kCommand,       kControllerStatus, kSetpoint,       kSimTruth,
    kJoystickRaw, kHealth, kLockstepClock, kLockstepAck,      kVehicleControl, kVehicleStatus,
};

}  // namespace pf::dds

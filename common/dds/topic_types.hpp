#pragma once
// The one table from topic name to generated type (idl/passiflight.idl), so tools that handle
// "any topic" (pf-topic, pf-bag play) dispatch without a chain of ifs each.
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include "dds/topics.hpp"
#include "passiflightPubSubTypes.h"

namespace pf::dds {

template <class PubSubType>
struct TypeTag {
    using type = PubSubType;
};

// Calls f(TypeTag<XPubSubType>{}) for the type carried by `topic`; false for an unknown topic.
template <class F>
bool visit_topic_type(std::string_view topic, F&& f) {
    if (topic == kMocapPose) return f(TypeTag<pf::msg::MocapPosePubSubType>{}), true;
    if (topic == kImu) return f(TypeTag<pf::msg::ImuStatePubSubType>{}), true;
    if (topic == kCommand) return f(TypeTag<pf::msg::ActuatorCommandPubSubType>{}), true;
    if (topic == kControllerStatus) return f(TypeTag<pf::msg::ControllerStatusPubSubType>{}), true;
    if (topic == kSetpoint) return f(TypeTag<pf::msg::SetpointPubSubType>{}), true;
    if (topic == kSimTruth) return f(TypeTag<pf::msg::SimTruthPubSubType>{}), true;
    if (topic == kJoystickRaw) return f(TypeTag<pf::msg::JoystickRawPubSubType>{}), true;
    if (topic == kHealth) return f(TypeTag<pf::msg::NodeHealthPubSubType>{}), true;
    if (topic == kLockstepClock) return f(TypeTag<pf::msg::LockstepClockPubSubType>{}), true;
    if (topic == kLockstepAck) return f(TypeTag<pf::msg::LockstepAckPubSubType>{}), true;
    if (topic == kVehicleControl) return f(TypeTag<pf::msg::VehicleControlPubSubType>{}), true;
    if (topic == kVehicleStatus) return f(TypeTag<pf::msg::VehicleStatusPubSubType>{}), true;
    return false;
}

// A fresh generated PubSubType whose DDS type name is `type_name` (e.g. "pf::msg::SimTruth");
// nullptr when no passiflight type has that name.
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> make_generated_type(const std::string& type_name);

// "pf/mocap/pose, pf/vehicle/imu, ..." for error messages.
std::string known_topics_list();

}  // namespace pf::dds

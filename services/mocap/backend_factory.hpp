#pragma once
#include <memory>

#include "dds/app.hpp"
#include "mocap/mocap_backend.hpp"
#include "mocap/mocap_config.hpp"

namespace pf::mocap {

// Chooses the backend by `type:` (sim, mock, natnet, vrpn). A new system is one MocapSource class
// plus a line in source_factory.cpp.
std::unique_ptr<MocapBackend> make_backend(MocapConfig config, dds::Participant& participant,
                                           dds::HealthPublisher& health, uint32_t vehicle,
                                           uint64_t period_ns);

}  // namespace pf::mocap

#pragma once
#include <memory>

#include "dds/app.hpp"
#include "mocap/mocap_backend.hpp"
#include "mocap/mocap_config.hpp"

namespace pf::mocap {

// Chooses the backend by its type string (config `backend:`). Unknown names are refused.
std::unique_ptr<MocapBackend> make_backend(const MocapConfig& config, dds::Participant& participant, uint32_t vehicle,
                                           uint64_t period_ns);

}  // namespace pf::mocap

#pragma once
// The one place that knows every motion-capture system: `type:` in the config -> a source.
#include <memory>

#include "mocap/mocap_config.hpp"
#include "mocap_source/source.hpp"

namespace pf::mocap {

// mock, natnet, vrpn; throws std::invalid_argument for another type (sim is not a source: it is the
// lockstep sensor of services/mocap/sim_backend).
std::unique_ptr<mocap_source::MocapSource> make_source(const MocapConfig& config);

}  // namespace pf::mocap

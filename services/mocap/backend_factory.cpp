#include "mocap/backend_factory.hpp"

#include <stdexcept>

#include "mocap/sim_backend.hpp"

namespace pf::mocap {

std::unique_ptr<MocapBackend> make_backend(const MocapConfig& config, dds::Participant& participant, uint32_t vehicle,
                                           uint64_t period_ns) {
  if (config.backend == "sim") return std::make_unique<SimBackend>(participant, config, vehicle, period_ns);
  throw std::invalid_argument("unknown mocap backend '" + config.backend + "' (available: sim)");
}

}  // namespace pf::mocap

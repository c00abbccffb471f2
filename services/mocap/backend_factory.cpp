#include "mocap/backend_factory.hpp"

#include <stdexcept>

#include "mocap/sim_backend.hpp"
#include "mocap/source_backend.hpp"
#include "mocap/source_factory.hpp"

namespace pf::mocap {

std::unique_ptr<MocapBackend> make_backend(MocapConfig config, dds::Participant& participant,
                                           dds::HealthPublisher& health, uint32_t vehicle,
                                           uint64_t period_ns) {
  if (config.type == "sim") return std::make_unique<SimBackend>(participant, config, vehicle, period_ns);
  if (config.clock == service::ClockMode::Lockstep) {
    throw std::invalid_argument(
        "mocap type '" + config.type +
        "' is a real system: it runs with --clock realtime only (lockstep: type sim)");
  }
  config.bodies = body_map(config, vehicle);
  return std::make_unique<SourceBackend>(make_source(config), config, health);
}

}  // namespace pf::mocap

#include <ctime>

#include <unistd.h>

#include "dds/app.hpp"

namespace pf::dds {
namespace {

constexpr std::size_t kNodeBound = 64;     // string<64> node in the IDL
constexpr std::size_t kDetailBound = 256;  // string<256> detail in the IDL

std::uint64_t realtime_ns() {
    timespec now{};
    ::clock_gettime(CLOCK_REALTIME, &now);
    return static_cast<std::uint64_t>(now.tv_sec) * 1'000'000'000ull +
           static_cast<std::uint64_t>(now.tv_nsec);
}

}  // namespace

HealthPublisher::HealthPublisher(Participant& participant, std::uint32_t vehicle, std::string node)
    : writer_(participant.make_writer<pf::msg::NodeHealthPubSubType>(kHealth)) {
    message_.vehicle_id(vehicle);
    message_.node(node.substr(0, kNodeBound));
    message_.pid(static_cast<std::uint32_t>(::getpid()));
    message_.state(pf::msg::HEALTH_STARTING);
}

bool HealthPublisher::set(std::uint8_t state, const std::string& detail) {
    std::lock_guard<std::mutex> lock(mutex_);
    message_.state(state);
    message_.detail(detail.substr(0, kDetailBound));
    message_.stamp_ns(realtime_ns());
    return writer_.write(message_);
}

std::uint8_t HealthPublisher::state() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return message_.state();
}

}  // namespace pf::dds

#include "support/msg_convert.hpp"

#include <cmath>

namespace pf::service {

bool all_finite(const std::array<double, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}
bool all_finite(const std::array<double, 4>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]) && std::isfinite(a[3]);
}

static uint64_t read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
}
uint64_t wall_clock_ns() { return read_clock(CLOCK_REALTIME); }
uint64_t monotonic_ns() { return read_clock(CLOCK_MONOTONIC); }

}  // namespace pf::service

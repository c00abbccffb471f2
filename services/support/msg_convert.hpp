#pragma once
// IDL arrays <-> Eigen. Quaternions travel scalar first (w, x, y, z).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <ctime>

namespace pf::service {

inline Eigen::Vector3d to_eigen(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
inline Eigen::Quaterniond to_eigen(const std::array<double, 4>& a) { return Eigen::Quaterniond(a[0], a[1], a[2], a[3]); }
inline std::array<double, 3> to_array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline std::array<double, 4> to_array(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

bool all_finite(const std::array<double, 3>& a);
bool all_finite(const std::array<double, 4>& a);

// CLOCK_REALTIME in ns: the stamp of real-time samples.
uint64_t wall_clock_ns();
// CLOCK_MONOTONIC in ns: for pacing and timeouts.
uint64_t monotonic_ns();

}  // namespace pf::service

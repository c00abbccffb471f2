#include "plot/flight_plots.hpp"

#include <cmath>

namespace pf::plot {

std::array<double, 3> rotation_vector(double w, double x, double y, double z) {
  // q and -q are one attitude; w >= 0 picks the representative with angle <= pi.
  if (w < 0.0) {
    w = -w;
    x = -x;
    y = -y;
    z = -z;
  }
  const double vector_norm = std::sqrt(x * x + y * y + z * z);
  if (vector_norm == 0.0) {
    return {0.0, 0.0, 0.0};
  }
  // atan2 equals acos(w) for unit q but keeps precision near the identity (w -> 1), where acos
  // loses half the digits, and is insensitive to small normalisation drift.
  const double half_angle = std::atan2(vector_norm, w);
  const double scale = 2.0 * half_angle / vector_norm;
  return {scale * x, scale * y, scale * z};
}

}  // namespace pf::plot

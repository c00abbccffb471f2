#include "joystick/stick_shaping.hpp"

#include <algorithm>
#include <cmath>

namespace pf::joystick {
namespace {
double clamp_or_zero(double v, double lo, double hi) { return std::isnan(v) ? 0.0 : std::clamp(v, lo, hi); }
}  // namespace

double shape(double x, const AxisShape& shape) {
  if (!std::isfinite(x)) return 0.0;
  const double db = clamp_or_zero(shape.deadband, 0.0, 1.0);
  const double expo = clamp_or_zero(shape.expo, 0.0, 1.0);
  const double magnitude = std::min(std::abs(x), 1.0);
  if (magnitude <= db) return 0.0;  // also covers db == 1: no division by zero below
  const double s = (magnitude - db) / (1.0 - db);
  const double y = (1.0 - expo) * s + expo * s * s * s;
  return std::copysign(y, x);
}

}  // namespace pf::joystick

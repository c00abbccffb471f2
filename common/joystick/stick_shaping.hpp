#pragma once
// Stick shaping as PX4 does it: a deadband so a stick at rest commands nothing, and an expo curve
// (linear blended with cubic) for fine control near the centre with full range at the end.

namespace pf::joystick {

struct AxisShape {
  double deadband = 0.1;  // [0, 1): fraction of the travel around the centre that reads as 0
  double expo = 0.6;      // [0, 1]: 0 linear, 1 cubic
};

// |x| <= deadband -> 0; else s = (|x| - db) / (1 - db), y = (1 - expo) s + expo s^3, sign of x.
// x clamped to [-1, 1]; a non-finite x gives 0. Continuous at the deadband edge, monotonic, and
// shape(+-1) = +-1. Parameters outside their range are clamped into it (a NaN one counts as 0),
// since an expo outside [0, 1] would make the curve non-monotonic.
double shape(double x, const AxisShape& shape);

}  // namespace pf::joystick

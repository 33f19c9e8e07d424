// QuadraticMap: y = max(a x^2 + b x + c, lower), the static map of the paper's eq. (24) (pressure
// of the hydraulic brake cylinder as a function of the actuator position, identified by least
// squares: y = 1.374 x^2 - 5.138 x + 2.778), with slope and rate outputs:
//
//   slope = dy/dx = 2 a x + b       (0 while clamped)
//   rate  = dy/dt = slope * x_dot   (0 when the optional input x_dot is not connected)
//
// Eq. (24) is negative between its roots x = 0.65563 and x = 3.0838 (minimum -2.0253 at
// x = 1.8697); lower = 0 clamps the pressure at zero there. The clamp is a mode switched by a
// zero crossing at a x^2 + b x + c = lower; this is Polynomial with coeffs = [a, b, c] (same code).
//
// Partials (free; all 0 while clamped, by the mode): dy/dx = 2 a x + b, dslope/dx = 2 a,
// drate/dx = 2 a x_dot, drate/dx_dot = 2 a x + b.
//
// | ports   | inputs: x, x_dot (optional); outputs: y, slope (from x), rate (from x, x_dot) |
// | params  | a = 1.374, b = -5.138, c = 2.778 (eq. 24); lower = -inf                       |
// | states  | discrete: clamped (0/1), only when lower is finite                            |
#pragma once

#include "blocksim/blocks/polynomial.hpp"

namespace blocksim {

class QuadraticMap : public ClampedPolynomial {
 public:
  static constexpr const char* kType = "QuadraticMap";
  static constexpr const char* kDoc =
      "y = max(a x^2 + b x + c, lower) (paper eq. 24 by default), with slope and rate outputs.";
  struct Params {
    double a = 1.374;
    double b = -5.138;
    double c = 2.778;
    double lower = -kInfinity;
  };
  static const ParamTable<Params>& param_table();
  explicit QuadraticMap(const Params& p);
};

}  // namespace blocksim

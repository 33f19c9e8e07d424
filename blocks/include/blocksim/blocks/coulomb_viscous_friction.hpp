// CoulombViscousFriction: y = coulomb sign(u) + viscous u, element-wise: a Coulomb (constant
// magnitude) friction force plus a viscous one, u being a velocity.
//
//   mode +1 (u > 0): y = coulomb + viscous u
//   mode  0 (u = 0): y = 0                       (sign(0) = 0, as Simulink's)
//   mode -1 (u < 0): y = -coulomb + viscous u
//
// The mode per element (a discrete state) keeps the branch smooth across trial states, so the
// jump of 2 coulomb at u = 0 happens exactly at the located crossing. As in Sign, u = 0 is a mode
// of its own with two zero crossings, "positive" (g = u, watched while the mode is <= 0) and
// "negative" (watched while it is >= 0). The modes, crossings, initial mode and refresh after a
// jump are PiecewiseBlock's (lo = hi = 0, Ties::Middle); see blocksim/blocks/piecewise_block.hpp.
//
// Partials (by the mode): dy/du = viscous in modes +-1 (and in mode 0, where y = viscous u = 0).
//
// | ports   | inputs: u (width); outputs: y (width)                                  |
// | params  | coulomb = 1 (>= 0), viscous = 1 (>= 0); width = 1                       |
// | states  | discrete: mode per element (-1/0/+1: the sign of u)                     |
#pragma once

#include "blocksim/blocks/piecewise_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class CoulombViscousFriction : public PiecewiseBlock {
 public:
  static constexpr const char* kType = "CoulombViscousFriction";
  static constexpr const char* kDoc =
      "Coulomb and viscous friction: y = coulomb sign(u) + viscous u.";
  struct Params {
    double coulomb = 1.0;
    double viscous = 1.0;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit CoulombViscousFriction(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  double coulomb_, viscous_;
};

}  // namespace blocksim

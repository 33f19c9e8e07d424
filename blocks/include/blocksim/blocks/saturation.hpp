// Saturation: y = min(max(u, lower), upper), element-wise.
//
//   mode -1: y = lower,   mode 0: y = u,   mode +1: y = upper.
//
// A mode per element (a discrete state) selects the branch, so the right-hand side stays smooth
// between events: a trial state past a limit still sees the branch of the current mode. Zero
// crossings u - upper and u - lower (only for finite limits) locate the corners to solver
// tolerance and switch the mode; "upper (rising)" is u going above upper. The modes, the
// crossings, the initial mode and the refresh after a jump are PiecewiseBlock's (lo = lower,
// hi = upper, ties keep the mode); see blocksim/blocks/piecewise_block.hpp.
//
// Partials (by the mode, not the signal): dy/du = 1 in mode 0, 0 in modes +-1.
//
// | ports   | inputs: u (width); outputs: y (width)                                |
// | params  | lower = -1, upper = 1 (+-inf allowed, lower < upper); width = 1        |
// | states  | discrete: mode per element (-1 lower, 0 linear, +1 upper)             |
#pragma once

#include "blocksim/blocks/piecewise_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Saturation : public PiecewiseBlock {
 public:
  static constexpr const char* kType = "Saturation";
  static constexpr const char* kDoc = "Saturation: y = min(max(u, lower), upper).";
  struct Params {
    double lower = -1.0;
    double upper = 1.0;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Saturation(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
};

}  // namespace blocksim

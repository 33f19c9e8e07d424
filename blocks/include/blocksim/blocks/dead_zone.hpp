// DeadZone: zero output inside [start, end], element-wise.
//
//   y = u - end     for u > end      (mode +1)
//   y = 0           for start <= u <= end (mode 0)
//   y = u - start   for u < start    (mode -1)
//
// As in Saturation, a mode per element selects the branch, so a trial state past an edge of the
// zone still sees the current branch; zero crossings u - end and u - start switch the mode
// ("end (rising)": u went above end). The modes are PiecewiseBlock's (lo = start, hi = end, ties
// keep the mode); see blocksim/blocks/piecewise_block.hpp.
//
// Partials (by the mode): dy/du = 1 in modes +-1, 0 in mode 0.
//
// | ports   | inputs: u (width); outputs: y (width)                               |
// | params  | start = -0.5, end = 0.5 (start <= end); width = 1                     |
// | states  | discrete: mode per element (-1 below, 0 inside, +1 above)             |
#pragma once

#include "blocksim/blocks/piecewise_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class DeadZone : public PiecewiseBlock {
 public:
  static constexpr const char* kType = "DeadZone";
  static constexpr const char* kDoc =
      "Dead zone: 0 inside [start, end], u - end above, u - start below.";
  struct Params {
    double start = -0.5;
    double end = 0.5;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit DeadZone(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
};

}  // namespace blocksim

// Sign: y = +1 for u > 0, 0 for u = 0, -1 for u < 0, element-wise.
//
// The output is the mode per element (a discrete state), switched by zero crossings, so it
// changes exactly at the located crossing and never at a trial state. Two zero crossings per
// element: "positive" (g = u, watched while the mode is <= 0) and "negative" (g = u, watched
// while the mode is >= 0); both are needed when u sits exactly at 0 and may leave either way.
// The modes are PiecewiseBlock's (lo = hi = 0, Ties::Middle: u = 0 is mode 0 of its own); see
// blocksim/blocks/piecewise_block.hpp.
//
// Partials: none (y is the mode; dy/du = 0 wherever it is differentiable): an empty pattern.
//
// | ports   | inputs: u (width); outputs: y (width)            |
// | params  | width = 1                                         |
// | states  | discrete: mode per element = the output (-1/0/+1) |
#pragma once

#include "blocksim/blocks/piecewise_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Sign : public PiecewiseBlock {
 public:
  static constexpr const char* kType = "Sign";
  static constexpr const char* kDoc = "Sign: y = -1, 0 or +1 as u < 0, u = 0 or u > 0.";
  struct Params {
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Sign(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
};

}  // namespace blocksim

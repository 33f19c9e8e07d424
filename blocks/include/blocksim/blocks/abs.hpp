// Abs: y = |u|, element-wise.
//
//   mode +1: y = u,   mode -1: y = -u.
//
// The mode per element keeps the branch smooth across trial states; the zero crossing "zero"
// (g = u) switches it. The modes are PiecewiseBlock's (one switching point lo = hi = 0, ties keep
// the mode, initially +1, so mode 0 never occurs); see blocksim/blocks/piecewise_block.hpp.
//
// Partials (by the mode): dy/du = mode (+1 or -1).
//
// | ports   | inputs: u (width); outputs: y (width)                      |
// | params  | width = 1                                                   |
// | states  | discrete: mode per element (+1 for u >= 0, -1 for u < 0)    |
#pragma once

#include "blocksim/blocks/piecewise_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Abs : public PiecewiseBlock {
 public:
  static constexpr const char* kType = "Abs";
  static constexpr const char* kDoc = "Absolute value: y = |u|.";
  struct Params {
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Abs(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
};

}  // namespace blocksim

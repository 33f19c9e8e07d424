// UnitDelay: the input one sample ago, y[k] = u[k-1].
//
//   y(t) = u(t_k-1)  for t_k <= t < t_k+1 (k >= 1),  t_k = offset + k sample_time,
//   y(t) = initial   for t < t_1.
//
// At each hit the output takes the value stored at the previous hit, then the input is stored.
// y never reads u at the same instant (no direct feedthrough), so a UnitDelay breaks algebraic
// loops. The stored value is u(t_k) as it is after every block's hit at t_k (the engine orders
// the hits of an instant, see blocksim/simulator.hpp), so in a loop it sees the loop's response
// to its new output.
//
// Partials: none (y is a discrete state): an empty pattern.
//
// | ports   | inputs: u (width); outputs: y (width, no feedthrough)                      |
// | params  | sample_time [s] (> 0, required), offset [s] = 0 (>= 0), initial = 0; width = 1 |
// | states  | discrete: output (width), stored input (width)                               |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/blocks/sampled_params.hpp"

namespace blocksim {

class UnitDelay : public Block {
 public:
  static constexpr const char* kType = "UnitDelay";
  static constexpr const char* kDoc = "Unit delay: y[k] = u[k-1], sampled every sample_time.";
  using Params = SampledParams;
  static const ParamTable<Params>& param_table();
  explicit UnitDelay(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void on_sample_hit(int sample, EventContext& ctx) const override;

 private:
  int width_;
};

}  // namespace blocksim

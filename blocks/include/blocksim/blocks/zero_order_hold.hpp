// ZeroOrderHold: samples u every sample_time (from offset on) and holds it.
//
//   y(t) = u(t_k)   for t_k <= t < t_k+1,  t_k = offset + k sample_time,
//   y(t) = initial  before the first hit.
//
// y reads only the held value, so between hits it does not feed through from u; at a hit it takes
// the value u(t_k), including the new value of another block sampled at the same instant (the
// engine orders the hits of an instant, see blocksim/simulator.hpp). A hold in a loop with no
// other delay is an algebraic loop at the hits and stops the run; use a UnitDelay there.
//
// Partials: none (y is a discrete state): an empty pattern.
//
// | ports   | inputs: u (width); outputs: y (width, no feedthrough)                      |
// | params  | sample_time [s] (> 0, required), offset [s] = 0 (>= 0), initial = 0; width = 1 |
// | states  | discrete: held value (width)                                               |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/blocks/sampled_params.hpp"

namespace blocksim {

class ZeroOrderHold : public Block {
 public:
  static constexpr const char* kType = "ZeroOrderHold";
  static constexpr const char* kDoc = "Zero-order hold: samples u every sample_time and holds it.";
  using Params = SampledParams;
  static const ParamTable<Params>& param_table();
  explicit ZeroOrderHold(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void on_sample_hit(int sample, EventContext& ctx) const override;

 protected:
  int width_;  // RateLimiter, a hold with another update at the hits, derives from this block
};

}  // namespace blocksim

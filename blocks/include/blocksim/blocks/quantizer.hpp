// Quantizer: y = q round(u / q), element-wise, on a grid of interval q.
//
// Mode per element (a discrete state): the current level k, y = k q. Between events the output
// is constant; two zero crossings per element watch the rounding boundaries of the current level:
// "up" (g = u - (k + 1/2) q; "up (rising)": u went above it) and "down" (g = u - (k - 1/2) q;
// "down (falling)"), so every step of y is located to solver tolerance and the handler moves to
// the level of u. Tie rule: on a boundary, u = (k +- 1/2) q, the current level is kept (the
// crossing fires once u is strictly past); at the start, and at a mode refresh after a jump of u
// at another block's event, the level is round(u / q) with halves away from zero (as C's round
// and Simulink's Quantizer: 0.25 with q = 0.5 gives 0.5, -0.25 gives -0.5).
//
// Partials: none (y is piecewise constant; dy/du = 0 between steps): an empty pattern. Refused
// by linearize (linearization_delay() = kLinearizationSteps): its zero slope would cut every
// loop through it; Simulink's "treat as gain when linearizing" is a Gain of 1 in its place.
//
// | ports   | inputs: u (width); outputs: y (width)                           |
// | params  | interval = 0.5 (> 0); width = 1                                  |
// | states  | discrete: level k per element (y = k interval)                   |
#pragma once

#include "blocksim/blocks/mode_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Quantizer : public ModeBlock {
 public:
  static constexpr const char* kType = "Quantizer";
  static constexpr const char* kDoc = "Quantizer: y = interval * round(u / interval).";
  struct Params {
    double interval = 0.5;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Quantizer(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  double linearization_delay() const override { return kLinearizationSteps; }

 private:
  void update_modes(EventContext& ctx, bool keep) const override;
  bool modes_stale(const Context& ctx) const override;

  double q_;
  int width_;
};

}  // namespace blocksim

// Saturation: y = min(max(u, lower), upper), element-wise.
//
//   mode -1: y = lower,   mode 0: y = u,   mode +1: y = upper.
//
// A mode per element (a discrete state) selects the branch, so the right-hand side stays smooth
// between events: a trial state past a limit still sees the branch of the current mode. Zero
// crossings u - upper and u - lower (only for finite limits) locate the corners to solver
// tolerance and switch the mode; "upper (rising)" is u going above upper. The initial mode is set
// from the input in initialize(). When u jumps across a limit at another block's event, a mode
// refresh (a time event at that instant) corrects the mode; see blocks/src/support.hpp.
//
// | ports   | inputs: u (width); outputs: y (width)                                |
// | params  | lower = -1, upper = 1 (+-inf allowed, lower < upper); width = 1        |
// | states  | discrete: mode per element (-1 lower, 0 linear, +1 upper)             |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Saturation : public Block {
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
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  double lower_, upper_;
  int width_;
  bool has_lower_, has_upper_;
  int per_;  // zero crossings per element: upper first, then lower
};

}  // namespace blocksim

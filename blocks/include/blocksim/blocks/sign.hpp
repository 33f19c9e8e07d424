// Sign: y = +1 for u > 0, 0 for u = 0, -1 for u < 0, element-wise.
//
// The output is the mode per element (a discrete state), switched by zero crossings, so it
// changes exactly at the located crossing and never at a trial state. Two zero crossings per
// element: "positive" (g = u, watched while the mode is <= 0) and "negative" (g = u, watched
// while the mode is >= 0); both are needed when u sits exactly at 0 and may leave either way.
// The initial mode is set from the input in initialize(); a mode refresh corrects it when u jumps
// at another block's event.
//
// | ports   | inputs: u (width); outputs: y (width)            |
// | params  | width = 1                                         |
// | states  | discrete: mode per element = the output (-1/0/+1) |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Sign : public Block {
 public:
  static constexpr const char* kType = "Sign";
  static constexpr const char* kDoc = "Sign: y = -1, 0 or +1 as u < 0, u = 0 or u > 0.";
  struct Params {
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Sign(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  int width_;
};

}  // namespace blocksim

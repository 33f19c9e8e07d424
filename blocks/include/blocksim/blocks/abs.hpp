// Abs: y = |u|, element-wise.
//
//   mode +1: y = u,   mode -1: y = -u.
//
// The mode per element keeps the branch smooth across trial states; the zero crossing "zero"
// (g = u) switches it, the initial mode is set from the input in initialize(), and a mode refresh
// corrects it when u jumps across 0 at another block's event.
//
// | ports   | inputs: u (width); outputs: y (width)                      |
// | params  | width = 1                                                   |
// | states  | discrete: mode per element (+1 for u >= 0, -1 for u < 0)    |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Abs : public Block {
 public:
  static constexpr const char* kType = "Abs";
  static constexpr const char* kDoc = "Absolute value: y = |u|.";
  struct Params {
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Abs(const Params& p);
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

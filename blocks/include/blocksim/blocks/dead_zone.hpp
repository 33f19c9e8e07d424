// DeadZone: zero output inside [start, end], element-wise.
//
//   y = u - end     for u > end      (mode +1)
//   y = 0           for start <= u <= end (mode 0)
//   y = u - start   for u < start    (mode -1)
//
// As in Saturation, a mode per element selects the branch, so a trial state past an edge of the
// zone still sees the current branch; zero crossings u - end and u - start switch the mode
// ("end (rising)": u went above end), the initial mode is set from the input in initialize(), and
// a mode refresh corrects the mode when u jumps at another block's event.
//
// | ports   | inputs: u (width); outputs: y (width)                               |
// | params  | start = -0.5, end = 0.5 (start <= end); width = 1                     |
// | states  | discrete: mode per element (-1 below, 0 inside, +1 above)             |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class DeadZone : public Block {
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
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  double start_, end_;
  int width_;
};

}  // namespace blocksim

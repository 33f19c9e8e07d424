// Ramp: y = initial_output                                      for t < start_time,
//       y = initial_output + slope (t - start_time)             for t >= start_time.
//
// The kink at start_time is a time event (as Step's switch), so the solver stops exactly there
// and never integrates across it; a discrete state (0 before, 1 after) keeps trial evaluations on
// the correct side.
//
// | ports   | outputs: y (no inputs)                                          |
// | params  | slope [1/s] = 1, start_time [s] = 0, initial_output = 0          |
// | states  | discrete: started (0/1)                                          |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Ramp : public Block {
 public:
  static constexpr const char* kType = "Ramp";
  static constexpr const char* kDoc =
      "Ramp: initial_output, then rising with `slope` from `start_time` on.";
  struct Params {
    double slope = 1.0;
    double start_time = 0.0;
    double initial_output = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Ramp(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  Params p_;
};

}  // namespace blocksim

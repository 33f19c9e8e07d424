// Step: y = initial for t < time, y = final for t >= time.
//
// The switch is a time event, so the solver stops exactly at `time` and never steps over it;
// a discrete state (0 before, 1 after) keeps trial evaluations on the correct side.
//
// | ports   | outputs: y                                        |
// | params  | time [s] = 1, initial = 0, final = 1              |
// | states  | discrete: switched (0/1)                          |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Step : public Block {
 public:
  static constexpr const char* kType = "Step";
  static constexpr const char* kDoc = "Step from `initial` to `final` at `time`.";
  struct Params {
    double time = 1.0;
    double initial = 0.0;
    double final = 1.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Step(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  Params p_;
};

}  // namespace blocksim

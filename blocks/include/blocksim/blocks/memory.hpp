// Memory: the input at the previous accepted step (Simulink's Memory), element-wise.
//
// With t_0 < t_1 < ... the points the engine accepts (the start, every solver step and every
// event instant; see Block::on_step_accepted):
//
//   y(t_0) = initial,
//   y(t)   = u(t_k+)   for t_k < t <= t_k+1,
//
// where u(t_k+) is the input as it is after the events at t_k. So at each accepted point
// y(t_k+1) = u(t_k): the logged value is the input one accepted step earlier, and y is constant
// over each step (left-continuous). At an event instant t_k, both logged rows (the left and the
// right limit) show u(t_k-1+); the value stored for the next step is the post-event input.
// The output reads only what the step hook stored, never u at the same instant (no direct
// feedthrough), so a Memory breaks algebraic loops, as in Simulink.
//
// What "previous step" means depends on the solver: the accepted points are CVODE's variable
// steps (with the hook, the engine steps one internal step at a time), so the result depends on
// rtol, atol and max_step, and each update is a jump that CVODE steps over without a restart
// (after a restart at t_k its first evaluation, at t_k itself, sees y(t_k)).
// For a result independent of the solver's steps use UnitDelay, the same update at fixed sample
// hits (y[k] = u[k-1] every sample_time).
//
// Partials: none (y is held between accepted points): an empty pattern. Linearisation: refused
// (a history of one solver step has no transfer function).
//
// | ports   | inputs: u (width); outputs: y (width, no feedthrough)                    |
// | params  | initial = 0 (the output at the start); width = 1                           |
// | work    | u at the latest accepted point, the output before it, its time (snapshots) |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Memory : public Block {
 public:
  static constexpr const char* kType = "Memory";
  static constexpr const char* kDoc =
      "Memory: the input at the previous accepted solver step, y(t_k+1) = u(t_k).";
  struct Params {
    double initial = 0.0;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Memory(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void on_step_accepted(const Context& ctx, Work& work) const override;
  std::unique_ptr<Work> make_work() const override;
  double linearization_delay() const override { return -1.0; }

 private:
  double initial_;
  int width_;
};

}  // namespace blocksim

// VariableTransportDelay: y(t) = u(t - D(t)),  D = min(max(d, 0), max_delay),
// and y = initial while t - D(t) < t0 (before the recorded history starts).
//
// The input u is recorded at every accepted step (DelayLine, cubic Hermite or linear between
// points, pruned to the last max_delay seconds; the step is limited to max_delay). The delay d
// is read at the same instant (direct feedthrough from d, not from u). When D(t) is shorter than
// the current step, the lookup reaches past the recorded history and reads its last point (the
// output then lags by up to one step; a TransportDelay with a fixed delay never does).
//
// A jump of u at t_e (an event) is held until the lookup time t - D(t) passes t_e, which a zero
// crossing ("release", t - D(t) - t_e) locates to solver tolerance; until then the output is the
// pre-jump value, after it the post-jump one. This assumes the lookup time moves forward
// (D' < 1, a causal delay); a lookup time that moves back across an already released jump reads
// the history right-continuously, without a further event.
//
// Partials: dy/dd = -u'(t - D) (the history's interpolant's slope) while 0 < d < max_delay and
// the lookup is inside the history; 0 when D is clamped, before t0 and while a jump is held;
// dy/du = 0 (y reads only the recorded history). linearization_delay() is -1: a varying delay
// has no fixed Pade approximation.
//
// | ports   | inputs: u (width), d (delay [s]); outputs: y (width; feedthrough from d)     |
// | params  | max_delay [s] (> 0) = 1, initial = 0, width = 1, interpolation cubic/linear    |
// | states  | none (history in per-run work)                                                |
#pragma once

#include <string>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class VariableTransportDelay : public Block {
 public:
  static constexpr const char* kType = "VariableTransportDelay";
  static constexpr const char* kDoc =
      "Variable transport delay: y(t) = u(t - d(t)), d clamped to [0, max_delay].";
  struct Params {
    double max_delay = 1.0;
    double initial = 0.0;
    int width = 1;
    std::string interpolation = "cubic";
  };
  static const ParamTable<Params>& param_table();
  explicit VariableTransportDelay(const Params& p);

  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;
  double linearization_delay() const override { return -1.0; }
  void on_step_accepted(const Context& ctx, Work& work) const override;
  std::unique_ptr<Work> make_work() const override;

 private:
  // y (and, when dy is not null, dy/d) at ctx.
  void eval(const Context& ctx, double* y, double* dy) const;
  Params p_;
  bool cubic_;
};

}  // namespace blocksim

// TransportDelay: y(t) = u(t - delay), and y = initial while t < t0 + delay.
//
// The input is recorded at every accepted step (DelayLine, cubic Hermite or linear between
// points). A jump of the input at t_e (an event) becomes a time event at t_e + delay, so a delayed
// step lands exactly; until that event the output holds the pre-jump value. The solver's step is
// limited to the delay, so lookups never reach past the recorded history; the history is pruned
// to the last `delay` seconds, so memory does not grow with the simulated time.
//
// Partials: delay = 0: dy/du = 1 (the diagonal); delay > 0: none (y reads only the recorded
// history, never the present input).
//
// | ports   | inputs: u (width); outputs: y (width; feeds through only when delay = 0) |
// | params  | delay >= 0 [s] = 1, initial = 0, width = 1, interpolation cubic/linear  |
// | states  | none (history in per-run work)                                          |
#pragma once

#include <string>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class TransportDelay : public Block {
 public:
  static constexpr const char* kType = "TransportDelay";
  static constexpr const char* kDoc = "Transport delay: y(t) = u(t - delay).";
  struct Params {
    double delay = 1.0;
    double initial = 0.0;
    int width = 1;
    std::string interpolation = "cubic";
  };
  static const ParamTable<Params>& param_table();
  explicit TransportDelay(const Params& p);

  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  double linearization_delay() const override { return p_.delay; }
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;
  void on_step_accepted(const Context& ctx, Work& work) const override;
  std::unique_ptr<Work> make_work() const override;

 private:
  Params p_;
  bool cubic_;
};

}  // namespace blocksim

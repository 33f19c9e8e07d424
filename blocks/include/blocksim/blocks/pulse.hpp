// Pulse: a rectangular wave between 0 and `amplitude`, low until `phase_delay`.
//
//   y = amplitude  when t >= phase_delay and (t - phase_delay) mod period < duty period,
//   y = 0          otherwise.
//
// Every edge is a time event, so the solver stops exactly on it. Edge n = 0, 1, 2, ... lies at
//   t_n = phase_delay + floor(n / 2) period            (n even: rising)
//   t_n = phase_delay + floor(n / 2) period + duty period   (n odd: falling),
// computed from the integer n each time (never by accumulating periods), so the edges do not
// drift over many periods. duty = 0 gives y = 0 and duty = 1 gives a single rising edge.
//
// | ports   | outputs: y (no inputs)                                                 |
// | params  | amplitude = 1, period [s] = 1 (> 0), duty = 0.5 (fraction in [0, 1]),   |
// |         | phase_delay [s] = 0 (>= 0)                                              |
// | states  | discrete: n = number of edges passed (odd: high)                        |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Pulse : public Block {
 public:
  static constexpr const char* kType = "Pulse";
  static constexpr const char* kDoc =
      "Pulse train: amplitude for duty * period of every period, from phase_delay on.";
  struct Params {
    double amplitude = 1.0;
    double period = 1.0;
    double duty = 0.5;
    double phase_delay = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit Pulse(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

  // Time of edge n (an integer value), kInfinity when there is none.
  double edge_time(double n) const;
  // Number of edges at or before t.
  double edges_through(double t) const;

 private:
  Params p_;
  double high_;  // duty * period
};

}  // namespace blocksim

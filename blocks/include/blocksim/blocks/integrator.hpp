// Integrator: dx/dt = u, y = x, x(t0) = x0, with optional limits and reset.
//
// Limits (lower, upper; +-inf: none), as Simulink's limited integrator: per element a mode
//   0 (free):          dx/dt = u
//   +1 (held at upper): dx/dt = 0, x = upper, while u >= 0
//   -1 (held at lower): dx/dt = 0, x = lower, while u <= 0.
// Zero crossings switch the mode: "upper" is x - upper while free (x reaches the limit: x is set
// to upper exactly and the element is held if u > 0) and u while held (u turns negative: the
// element is free again); "lower" likewise. A mode refresh corrects the mode when u jumps at
// another block's event (e.g. a Step reversing u while held).
//
// Reset (reset = "rising" / "falling" / "either"): an extra input `reset`; on an edge of it every
// element is set back to x0, or with reset_to = "input" to the extra input `x_reset` as it is
// at the edge (Simulink's external initial condition: x <- -e v at a bounce). An edge is the reset
// signal changing between r > 0 and r <= 0 (rising: to r > 0, falling: to r <= 0), found by the
// zero crossing "reset" when r moves continuously and by a refresh at the event when r jumps (a
// Step or Pulse). y does not feed through from `reset` or `x_reset`: the new state shows from the
// reset instant on.
//
// Partials: dy/dx = 1; d(dx/dt)/du = 1 while free, 0 while held at a limit (the mode);
// none from `reset` and `x_reset` (their edges are events).
//
// | ports   | inputs: u (width), reset (1; only when reset != "none"), x_reset (width;  |
// |         | only when reset_to = "input");                                             |
// |         | outputs: y (width, no feedthrough)                                         |
// | params  | x0: vector = [0] (its length sets the width); lower = -inf, upper = inf     |
// |         | (lower < upper, x0 within); reset: "none" / "rising" / "falling" / "either" |
// |         | reset_to: "x0" / "input" (needs a reset)                                    |
// | states  | continuous: x (width); discrete: mode per element (with limits),            |
// |         | reset side r > 0 (with reset)                                                |
#pragma once

#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Integrator : public Block {
 public:
  static constexpr const char* kType = "Integrator";
  static constexpr const char* kDoc =
      "Integrator: dx/dt = u, y = x; optional limits (lower, upper) and reset on an edge.";
  struct Params {
    std::vector<double> x0{0.0};
    double lower = -kInfinity;
    double upper = kInfinity;
    std::string reset = "none";
    std::string reset_to = "x0";
  };
  static const ParamTable<Params>& param_table();
  explicit Integrator(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  enum class Reset { None, Rising, Falling, Either };
  int limit_mode(double x, double u, int m) const;
  bool mode_agrees(int m, double u) const;
  void settle(EventContext& ctx, int k) const;  // clamp x[k] to the limits and set its mode
  // An edge of the reset signal (to r > 0 when rising): records the side, resets if it counts.
  void apply_reset_edge(EventContext& ctx, bool rising) const;

  int width_;
  std::vector<double> x0_;
  double lower_, upper_;
  bool has_lower_, has_upper_, limited_;
  int per_;  // limit zero crossings per element
  Reset reset_;
  int side_;              // index of the reset side in xd()
  int reset_input_ = -1;  // the input `x_reset` (reset_to = "input"), or -1
};

}  // namespace blocksim

// StepInfo: step-response metrics (as MATLAB's stepinfo) measured during the run. Every level
// crossing is located by the solver's root finder, not read off the output grid.
//
// With D = final - initial, s = sign(D) (the step's direction) and only t >= t_step counted:
//
//   rise_time    = t_high - t_low, t_L = the first crossing of level L in the step's direction
//                  at or after t_step (t_step itself when u is already past L there), with
//                  L_low = initial + rise_low D, L_high = initial + rise_high D;
//                  -1 while u has not reached L_high.
//   peak         = the extreme of u over [t_step, t] in the step's direction (the maximum for
//                  D > 0, the minimum for D < 0); t_peak = its time - t_step (the earliest).
//   overshoot    = max(0, s (peak - final)) / |D|              (a fraction: 0.1 is 10 %)
//   undershoot   = max(0, s (initial - trough)) / |D|, trough = the extreme of u over
//                  [t_step, t] in the opposite direction
//   settling_b   = sup{ tau in [t_step, t] : |u(tau) - final| > b |D| } - t_step, or 0 when u
//                  stays inside the band from t_step on (b = band_2 for settling_2, band_5 for
//                  settling_5): the last time u was outside the band. It is the time of the last
//                  crossing of the band's edge, and t - t_step while u is outside the band now
//                  (not settled yet: it then grows with the time).
//   steady_error = final - u(t)
//
// Before t_step: peak = initial, every other output 0 (steady_error: final - u).
//
// How the extremes are found:
// - u_dot connected (it must be du/dt): the extremes of u are the zeros of u_dot located by the
//   root finder (falling: a maximum, rising: a minimum), compared with the ends of the interval
//   (u at the first accepted point at or after t_step, and u now). Exact to solver tolerance.
// - u_dot unconnected: peak and trough are the largest/smallest values of u at the accepted
//   solver steps and events at or after t_step, and u now. The error is of the order of
//   |u''| h^2 / 8 for a step h across the extremum: connect a derivative (a plant state, or a
//   Derivative block with a small tau) for an exact peak.
// The block asks for every accepted step (so the run uses CVODE's one-step mode), and t_step is
// a time event (so the solver stops there and u(t_step) is a sample).
//
// Read the outputs at the last sample for the metrics of the whole run; at earlier samples
// they are the metrics so far. peak, t_peak, overshoot, undershoot and steady_error include
// the present value of u (feedthrough from u); rise_time and settling_b depend on the located
// crossings and the time only (no feedthrough).
//
// Modes (discrete states, +-1) record the side of each level (u vs L_low, L_high, each band's
// edge, the sign of u_dot); zero crossings switch them, and a mode that disagrees with its
// signal after another block's event (a jump) is refreshed by a time event, as in Saturation.
//
// | ports   | inputs: u, u_dot (optional); outputs: overshoot, peak, t_peak, rise_time,      |
// |         | settling_2, settling_5, undershoot, steady_error                              |
// | params  | final (required), initial = 0, t_step [s] = 0, band_2 = 0.02, band_5 = 0.05,   |
// |         | rise_low = 0.1, rise_high = 0.9                                               |
// | states  | discrete: modes, located crossing times and extremes; work: sampled extremes  |
#pragma once

#include <memory>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class StepInfo : public Block {
 public:
  static constexpr const char* kType = "StepInfo";
  static constexpr const char* kDoc =
      "Step-response metrics (overshoot, peak, rise and settling times) located by root finding.";
  struct Params {
    double final = 1.0;
    double initial = 0.0;
    double t_step = 0.0;
    double band_2 = 0.02;
    double band_5 = 0.05;
    double rise_low = 0.1;
    double rise_high = 0.9;
  };
  enum Input { kU = 0, kUDot = 1 };
  enum Output {
    kOvershoot = 0,
    kPeak,
    kTPeak,
    kRiseTime,
    kSettling2,
    kSettling5,
    kUndershoot,
    kSteadyError
  };

  static const ParamTable<Params>& param_table();
  explicit StepInfo(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;
  void on_step_accepted(const Context& ctx, Work& work) const override;
  std::unique_ptr<Work> make_work() const override;

 private:
  static constexpr int kModes = 5;  // low, high, band 2, band 5, slope
  struct Extremes {
    double hi_u, hi_t, lo_u, lo_t;  // in the step's direction: hi = peak, lo = trough
  };
  // The signed distances whose signs are the modes (u_dot: 1 when unconnected).
  void distances(const Context& ctx, double* d) const;
  // Re-derives every mode from its signal and records what changed (a crossing at time t).
  void update(EventContext& ctx) const;
  Extremes extremes(const Context& ctx) const;
  // t_low or t_high (-1: not reached yet).
  double level_time(const Context& ctx, int level) const;
  bool measuring(double t) const;

  Params p_;
  double delta_, s_, abs_delta_, level_[2], half_width_[2];
};

}  // namespace blocksim

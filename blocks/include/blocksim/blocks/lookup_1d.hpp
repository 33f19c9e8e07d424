// Lookup1D: a one-dimensional lookup table y = f(u), element-wise.
//
// Breakpoints bp[0] < ... < bp[n-1] (n >= 2) and table values v[0..n-1]:
//   linear:  y = (1 - w) v[i] + w v[i+1],  w = (u - bp[i]) / (bp[i+1] - bp[i]),  bp[i] <= u <
//   bp[i+1]; nearest: y = v[j] for the breakpoint nearest to u (a midpoint goes to the upper one);
//   cubic:   the natural cubic spline through (bp[i], v[i]) (second derivative 0 at bp[0] and
//            bp[n-1]; C2 everywhere inside).
// Outside [bp[0], bp[n-1]]: extrapolation "clip" holds the end value (y = v[0] or v[n-1]);
// "linear" continues the end segment's line (linear) or the spline's tangent at the end
// breakpoint (cubic: with the natural end condition the extension is C2). Nearest is always
// clipped ("linear" is refused).
//
// Modes and events: a mode per element (a discrete state) is the interval u lies in, between
// consecutive switching points: the breakpoints for linear and cubic (kinks; for cubic the
// segment selects the polynomial piece), the midpoints for nearest (jumps). The formula of the
// current mode is used for trial states, so the right-hand side is smooth between events; two
// zero crossings per element (the mode's lower and upper switching point) locate the next one to
// solver tolerance and switch the mode. The initial mode is set from u in initialize(); when u
// jumps at another block's event a mode refresh (a time event at that instant) corrects it. On a
// switching point the current mode is kept (see blocksim/blocks/lookup_modes.hpp and
// blocks/src/lookup_axis.hpp). Zero crossings: "lower", "upper" ("u[k] lower", ... for width > 1).
//
// Partials (by the mode): dy/du = the segment's slope (v[i+1] - v[i]) / (bp[i+1] - bp[i]) for
// linear, the spline's derivative for cubic, 0 for nearest and in a clipped region.
//
// | ports   | inputs: u (width); outputs: y (width)                                      |
// | params  | breakpoints (strictly increasing, >= 2, required); table (same length,      |
// |         | required); method = linear/nearest/cubic; extrapolation = clip/linear;      |
// |         | width = 1                                                                   |
// | states  | discrete: mode per element (interval index, -1 below the first switching    |
// |         | point)                                                                      |
#pragma once

#include <array>
#include <string>
#include <vector>

#include "blocksim/blocks/lookup_modes.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Lookup1D : public LookupModes {
 public:
  static constexpr const char* kType = "Lookup1D";
  static constexpr const char* kDoc =
      "1-D lookup table y = f(u): linear, nearest or natural cubic spline, clipped or linearly "
      "extrapolated; breakpoints located by zero crossings.";
  struct Params {
    std::vector<double> breakpoints;
    std::vector<double> table;
    std::string method = "linear";
    std::string extrapolation = "clip";
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Lookup1D(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  // y and dy/du of one element in mode m.
  void eval(double u, int m, double& y, double& dy) const;

  std::vector<double> v_;
  bool cubic_;
  // Cubic only: per mode m (index m + 1), y = c0 + c1 d + c2 d^2 + c3 d^3 with d = u - base.
  std::vector<std::array<double, 4>> poly_;
  std::vector<double> base_;
  int width_;
};

}  // namespace blocksim

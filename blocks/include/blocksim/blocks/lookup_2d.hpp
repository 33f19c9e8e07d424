// Lookup2D: a two-dimensional lookup table y = f(u1, u2).
//
// Row breakpoints r[0] < ... < r[n-1] for u1, column breakpoints c[0] < ... < c[m-1] for u2
// (n, m >= 2), table T (n x m), T(i, j) the output at (r[i], c[j]):
//   linear (bilinear): with wr = (u1 - r[i]) / (r[i+1] - r[i]), wc = (u2 - c[j]) / (c[j+1] - c[j]),
//     y = (1 - wr) ((1 - wc) T(i, j) + wc T(i, j+1)) + wr ((1 - wc) T(i+1, j) + wc T(i+1, j+1));
//   nearest: y = T at the nearest row and the nearest column breakpoint (a midpoint goes up).
// Outside the grid, per axis: extrapolation "clip" holds the axis at its end breakpoint,
// "linear" continues the end cell's bilinear formula. Nearest is always clipped.
//
// Modes and events, per axis as in Lookup1D (see blocksim/blocks/lookup_modes.hpp): a mode
// (discrete state) is the interval of the axis's switching points (breakpoints for linear,
// midpoints for nearest) its input lies in; two zero crossings per axis ("row lower", "row
// upper", "column lower", "column upper") locate the next switching point on either side to
// solver tolerance; initialize() and a mode refresh after input jumps set the modes from the
// inputs. The formula of the current cell is used for trial states.
//
// Partials (by the modes): dy/du1 = dwr/du1 ((1 - wc) (T(i+1, j) - T(i, j)) + wc (T(i+1, j+1) -
// T(i, j+1))), dy/du2 likewise; dw/du = 1 / (breakpoint spacing) inside (or extrapolated), 0 when
// clipped and for nearest.
//
// | ports   | inputs: u1 (row input), u2 (column input); outputs: y                       |
// | params  | row_breakpoints, column_breakpoints (strictly increasing, >= 2, required);   |
// |         | table (rows x columns, required); method = linear/nearest; extrapolation =   |
// |         | clip/linear                                                                  |
// | states  | discrete: row mode, column mode (interval indices, -1 below the first)       |
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "blocksim/blocks/lookup_modes.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Lookup2D : public LookupModes {
 public:
  static constexpr const char* kType = "Lookup2D";
  static constexpr const char* kDoc =
      "2-D lookup table y = f(u1, u2): bilinear or nearest, clipped or linearly extrapolated; "
      "breakpoints located by zero crossings.";
  struct Params {
    std::vector<double> row_breakpoints;
    std::vector<double> column_breakpoints;
    Eigen::MatrixXd table;
    std::string method = "linear";
    std::string extrapolation = "clip";
  };
  static const ParamTable<Params>& param_table();
  explicit Lookup2D(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  // y and its partials with respect to u1 and u2 at the current modes.
  void eval(const Context& ctx, double& y, double& dy1, double& dy2) const;

  Eigen::MatrixXd table_;
};

}  // namespace blocksim

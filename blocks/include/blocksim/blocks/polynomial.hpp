// Polynomial: y = max(p(x), lower), p(x) = c_0 x^n + c_1 x^(n-1) + ... + c_n (MATLAB polyval
// order: `coeffs` in descending powers), with its slope and its rate of change:
//
//   slope = dy/dx = p'(x)           (0 while clamped)
//   rate  = dy/dt = slope * x_dot   (0 when the optional input x_dot is not connected)
//
// The clamp (e.g. lower = 0 for a pressure that cannot go negative) is a mode: a zero crossing
// at g = p(x) - lower switches a discrete state (0 free, 1 clamped) so that the solver sees a
// smooth right-hand side between events (past the crossing, trial states keep the branch of the
// current mode) and the corner is located to tolerance. The mode is set from the input at the
// start. With lower = -inf (the default) there is neither mode nor zero crossing.
//
// Partials (free; all 0 while clamped, by the mode): dy/dx = p'(x), dslope/dx = p''(x),
// drate/dx = p''(x) x_dot, drate/dx_dot = p'(x) (0 when x_dot is not connected).
//
// | ports   | inputs: x, x_dot (optional); outputs: y, slope (from x), rate (from x, x_dot) |
// | params  | coeffs = [1, 0] (y = x), descending powers; lower = -inf                      |
// | states  | discrete: clamped (0/1), only when lower is finite                            |
//
// QuadraticMap (quadratic_map.hpp) is the same block with y = a x^2 + b x + c.
#pragma once

#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

// The shared implementation of Polynomial and QuadraticMap (not registered by itself).
class ClampedPolynomial : public Block {
 public:
  // Ports, as indices.
  enum Input { kX = 0, kXDot = 1 };
  enum Output { kY = 0, kSlope = 1, kRate = 2 };

  // p(x) and p'(x) by Horner's rule.
  static void evaluate(const std::vector<double>& coeffs, double x, double* p, double* dp);

  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;
  void initialize(EventContext& ctx) const override;

 protected:
  // `coeffs` in descending powers (non-empty, finite); lower < +inf. Throws ParamError naming
  // `coeffs_param` or "lower".
  ClampedPolynomial(std::vector<double> coeffs, double lower, const char* coeffs_param);

 private:
  std::vector<double> coeffs_;
  double lower_;
  bool clamp_;
};

class Polynomial : public ClampedPolynomial {
 public:
  static constexpr const char* kType = "Polynomial";
  static constexpr const char* kDoc =
      "y = max(polyval(coeffs, x), lower), with slope dy/dx and rate dy/dt = slope * x_dot.";
  struct Params {
    std::vector<double> coeffs{1.0, 0.0};
    double lower = -kInfinity;
  };
  static const ParamTable<Params>& param_table();
  explicit Polynomial(const Params& p);
};

}  // namespace blocksim

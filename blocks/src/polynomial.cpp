#include "blocksim/blocks/polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace blocksim {

void ClampedPolynomial::evaluate(const std::vector<double>& coeffs, double x, double* p,
                                 double* dp) {
  double v = 0.0, d = 0.0;
  for (double c : coeffs) {  // Horner: d tracks the derivative of the partial polynomial
    d = d * x + v;
    v = v * x + c;
  }
  *p = v;
  *dp = d;
}

ClampedPolynomial::ClampedPolynomial(std::vector<double> coeffs, double lower,
                                     const char* coeffs_param)
    : coeffs_(std::move(coeffs)), lower_(lower), clamp_(std::isfinite(lower)) {
  declare_no_time_events();
  if (coeffs_.empty())
    throw ParamError(coeffs_param, "must have at least one coefficient",
                     "descending powers as in MATLAB polyval, e.g. [1, 0] for y = x");
  if (lower_ == kInfinity)
    throw ParamError("lower", "must be below +inf", "use -inf (the default) for no clamp");
  add_input("x");
  add_input("x_dot", 1, true);
  add_output("y", 1, Feedthrough::inputs({kX}));
  add_output("slope", 1, Feedthrough::inputs({kX}));
  add_output("rate", 1, Feedthrough::inputs({kX, kXDot}));
  if (clamp_) {
    add_discrete_states({0.0});
    add_zero_crossing("lower");
  }
  declare_partial(Of::output(kY), Wrt::input(kX));
  declare_partial(Of::output(kSlope), Wrt::input(kX));
  declare_partial(Of::output(kRate), Wrt::input(kX));
  declare_partial(Of::output(kRate), Wrt::input(kXDot));
  provide_partials();
}

void ClampedPolynomial::calc_partials(const Context& ctx, double* values) const {
  if (clamp_ && ctx.xd()[0] != 0.0) {  // the mode, as in calc_output: constant outputs
    std::fill(values, values + 4, 0.0);
    return;
  }
  // p, p' and p'' by Horner's rule.
  const double x = ctx.in(kX);
  double v = 0.0, d = 0.0, dd = 0.0;
  for (double c : coeffs_) {
    dd = dd * x + 2.0 * d;
    d = d * x + v;
    v = v * x + c;
  }
  const bool xdot = ctx.connected(kXDot);
  values[0] = d;                                // dy/dx = p'
  values[1] = dd;                               // dslope/dx = p''
  values[2] = xdot ? dd * ctx.in(kXDot) : 0.0;  // drate/dx = p'' x_dot
  values[3] = xdot ? d : 0.0;                   // drate/dx_dot = p'
}

void ClampedPolynomial::calc_output(const Context& ctx, int port, double* y) const {
  const bool clamped = clamp_ && ctx.xd()[0] != 0.0;
  if (clamped) {
    y[0] = port == kY ? lower_ : 0.0;
    return;
  }
  double p, dp;
  evaluate(coeffs_, ctx.in(kX), &p, &dp);
  switch (port) {
    case kY:
      y[0] = p;
      break;
    case kSlope:
      y[0] = dp;
      break;
    default:
      y[0] = ctx.connected(kXDot) ? dp * ctx.in(kXDot) : 0.0;
  }
}

void ClampedPolynomial::calc_zero_crossings(const Context& ctx, double* g) const {
  double p, dp;
  evaluate(coeffs_, ctx.in(kX), &p, &dp);
  g[0] = p - lower_;
}

void ClampedPolynomial::on_zero_crossing(int, bool rising, EventContext& ctx) const {
  ctx.xd_mut()[0] = rising ? 0.0 : 1.0;  // falling through `lower`: clamp; rising: release
}

void ClampedPolynomial::initialize(EventContext& ctx) const {
  if (!clamp_) return;
  double p, dp;
  evaluate(coeffs_, ctx.in(kX), &p, &dp);
  ctx.xd_mut()[0] = p < lower_ ? 1.0 : 0.0;
}

const ParamTable<Polynomial::Params>& Polynomial::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("coeffs", &Params::coeffs, "",
                  "coefficients in descending powers (MATLAB polyval order)")
          .number("lower", &Params::lower, "",
                  "lower clamp of y (-inf: none; e.g. 0 for a pressure)", check::extended());
  return t;
}

Polynomial::Polynomial(const Params& p) : ClampedPolynomial(p.coeffs, p.lower, "coeffs") {}

}  // namespace blocksim

#include "rate_limited_lag.hpp"

#include <algorithm>
#include <cmath>

using namespace blocksim;

// [tutorial-table]
const ParamTable<RateLimitedLag::Params>& RateLimitedLag::param_table() {
  static const auto t = ParamTable<Params>()
                            .number("tau", &Params::tau, "s", "time constant", check::positive())
                            .number("rate", &Params::rate, "1/s", "rate limit", check::positive())
                            .number("x0", &Params::x0, "", "initial output");
  return t;
}
// [tutorial-table]

// [tutorial-calc]
RateLimitedLag::RateLimitedLag(const Params& p) : p_(p) {
  add_input("u");
  add_output("y", 1, Feedthrough::none());  // y = x reads no input now: breaks loops
  add_states({p.x0});
  add_zero_crossing("upper");
  add_zero_crossing("lower");
  declare_jacobian();
}

void RateLimitedLag::calc_output(const Context& ctx, int, double* y) const { y[0] = ctx.x()[0]; }

void RateLimitedLag::calc_derivatives(const Context& ctx, double* dx) const {
  const double v = (ctx.in(0) - ctx.x()[0]) / p_.tau;
  dx[0] = std::clamp(v, -p_.rate, p_.rate);
}

void RateLimitedLag::calc_zero_crossings(const Context& ctx, double* g) const {
  const double v = (ctx.in(0) - ctx.x()[0]) / p_.tau;
  g[0] = v - p_.rate;
  g[1] = v + p_.rate;
}
// [tutorial-calc]

// [tutorial-partials]
// Optional: which states and inputs each derivative and output depends on, and the partial
// derivatives. x' = sat(v), v = (u - x) / tau: d/dx = -1/tau and d/du = 1/tau while the rate
// is not limited, 0 while it is; y = x: dy/dx = 1.
void RateLimitedLag::declare_jacobian() {
  declare_partial(Of::derivative(0), Wrt::state(0));  // values[0]
  declare_partial(Of::derivative(0), Wrt::input(0));  // values[1]
  declare_partial(Of::output(0), Wrt::state(0));      // values[2]
  provide_partials();
}

void RateLimitedLag::calc_partials(const Context& ctx, double* values) const {
  const double v = (ctx.in(0) - ctx.x()[0]) / p_.tau;
  const double slope = std::fabs(v) < p_.rate ? 1.0 / p_.tau : 0.0;
  values[0] = -slope;
  values[1] = slope;
  values[2] = 1.0;
}
// [tutorial-partials]

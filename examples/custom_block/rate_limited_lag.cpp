#include "rate_limited_lag.hpp"

#include <algorithm>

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

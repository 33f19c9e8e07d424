#include "blocksim/blocks/delay_robust_smc.hpp"

#include <cmath>
#include <sstream>

#include "support.hpp"

namespace blocksim {

namespace {
std::string num(double x) { return format_number(x); }
}  // namespace

const ParamTable<DelayRobustSMC::Params>& DelayRobustSMC::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("w_n1", &Params::w_n1, "rad/s", "lower bound of the natural frequency",
                  check::positive())
          .required()
          .number("w_n2", &Params::w_n2, "rad/s", "upper bound of the natural frequency",
                  check::positive())
          .required()
          .number("zeta_1", &Params::zeta_1, "", "lower bound of the damping ratio",
                  check::nonnegative())
          .required()
          .number("zeta_2", &Params::zeta_2, "", "upper bound of the damping ratio",
                  check::nonnegative())
          .required()
          .number("lambda", &Params::lambda, "1/s", "slope of the sliding line S = e' + lambda e",
                  check::positive())
          .required()
          .number("eta", &Params::eta, "", "reaching margin: S S' <= -eta |S| (units of S')",
                  check::positive())
          .number("boundary", &Params::boundary, "",
                  "boundary layer width in S (0: ideal sign, chatters)", check::nonnegative());
  return t;
}

DelayRobustSMC::DelayRobustSMC(const Params& p)
    : SlidingModeBase(p.boundary),
      p_(p),
      w_hat_(std::sqrt(p.w_n1 * p.w_n2)),
      zeta_hat_(std::sqrt(p.zeta_1 * p.zeta_2)) {
  if (p.w_n2 < p.w_n1)
    throw ParamError("w_n2", "must be >= w_n1 = " + num(p.w_n1) + ", got " + num(p.w_n2),
                     "[w_n1, w_n2] is the interval of the natural frequency");
  if (p.zeta_2 < p.zeta_1)
    throw ParamError("zeta_2", "must be >= zeta_1 = " + num(p.zeta_1) + ", got " + num(p.zeta_2),
                     "[zeta_1, zeta_2] is the interval of the damping ratio");
  add_input("y_ref");
  add_input("y_pred");
  add_input("yd_pred");
  add_input("yref_dot", 1, true);
  add_input("yref_ddot", 1, true);
  add_output("u", 1, Feedthrough::all());
  add_output("S", 1, Feedthrough::inputs({kYRef, kYPred, kYDotPred, kYRefDot}));
  add_output("e", 1, Feedthrough::inputs({kYRef, kYPred}));
  add_output("rho", 1, Feedthrough::all());
  for (int q = 0; q < 5; ++q) declare_partial(Of::output(kU), Wrt::input(q));
  for (int q : {kYRef, kYPred, kYDotPred, kYRefDot}) declare_partial(Of::output(kS), Wrt::input(q));
  for (int q : {kYRef, kYPred}) declare_partial(Of::output(kE), Wrt::input(q));
  for (int q : {kYPred, kYDotPred, kYRefDot, kYRefDDot})
    declare_partial(Of::output(kRho), Wrt::input(q));
  provide_partials();
  pattern_ = jacobian_pattern();
}

void DelayRobustSMC::calc_partials(const Context& ctx, double* values) const {
  // Columns: the inputs; d|a| = sign(a) da (0 at a = 0).
  auto sgn = [](double a) { return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0); };
  const double y_ref = ctx.in(kYRef), yp = ctx.in(kYPred), yp_dot = ctx.in(kYDotPred);
  const double yref_dot = ctx.in(kYRefDot), yref_ddot = ctx.in(kYRefDDot);
  const double e = y_ref - yp, e_dot = yref_dot - yp_dot, s = e_dot + p_.lambda * e;
  const double w2 = w_hat_ * w_hat_, w12 = p_.w_n1 * p_.w_n1;
  const double f_hat = -2.0 * zeta_hat_ * w_hat_ * yp_dot - w2 * yp;
  const double u_eq = (yref_ddot - f_hat + p_.lambda * e_dot) / w2;
  const double kd = 2.0 * (p_.zeta_2 * p_.w_n2 - zeta_hat_ * w_hat_), kp = p_.w_n2 * p_.w_n2 - w2;
  const double rho = (kd * std::fabs(yp_dot) + kp * std::fabs(yp) + p_.eta) / w12 +
                     (w2 / w12 - 1.0) * std::fabs(u_eq);
  const double sw = switching(ctx, s), dsw = switching_slope(s);
  double de[5] = {1.0, -1.0, 0.0, 0.0, 0.0}, dedot[5] = {0.0, 0.0, -1.0, 1.0, 0.0};
  double dfhat[5] = {0.0, -w2, -2.0 * zeta_hat_ * w_hat_, 0.0, 0.0};
  double dfbound[5] = {0.0, kp * sgn(yp), kd * sgn(yp_dot), 0.0, 0.0};
  support::LocalJacobian J = {};  // rows u, S, e, rho
  for (int c = 0; c < 5; ++c) {
    const double ds = dedot[c] + p_.lambda * de[c];
    const double dueq = ((c == kYRefDDot ? 1.0 : 0.0) - dfhat[c] + p_.lambda * dedot[c]) / w2;
    const double drho = dfbound[c] / w12 + (w2 / w12 - 1.0) * sgn(u_eq) * dueq;
    J[kU][c] = dueq + drho * sw + rho * dsw * ds;
    J[kS][c] = ds;
    J[kE][c] = de[c];
    J[kRho][c] = drho;
  }
  support::scatter(J, pattern_, 0, values);
}

SlidingModeBase::Surface DelayRobustSMC::surface(const Context& ctx) const {
  const double y_ref = ctx.in(kYRef), yp = ctx.in(kYPred);
  const double yref_dot = ctx.in(kYRefDot), yp_dot = ctx.in(kYDotPred);
  const double e = y_ref - yp, e_dot = yref_dot - yp_dot;
  return {e_dot + p_.lambda * e, std::fabs(e_dot) + p_.lambda * std::fabs(e)};
}

void DelayRobustSMC::calc_output(const Context& ctx, int port, double* y) const {
  const double y_ref = ctx.in(kYRef), yp = ctx.in(kYPred), yp_dot = ctx.in(kYDotPred);
  const double yref_dot = ctx.in(kYRefDot), yref_ddot = ctx.in(kYRefDDot);
  const double e = y_ref - yp;
  if (port == kE) {
    y[0] = e;
    return;
  }
  const double e_dot = yref_dot - yp_dot;
  const double s = e_dot + p_.lambda * e;
  if (port == kS) {
    y[0] = s;
    return;
  }
  const double w2 = w_hat_ * w_hat_, w12 = p_.w_n1 * p_.w_n1;
  const double f_hat = -2.0 * zeta_hat_ * w_hat_ * yp_dot - w2 * yp;  // (18)
  const double u_eq = (yref_ddot - f_hat + p_.lambda * e_dot) / w2;   // (20)
  const double f_bound = 2.0 * (p_.zeta_2 * p_.w_n2 - zeta_hat_ * w_hat_) * std::fabs(yp_dot) +
                         (p_.w_n2 * p_.w_n2 - w2) * std::fabs(yp);                   // (19)
  const double rho = (f_bound + p_.eta) / w12 + (w2 / w12 - 1.0) * std::fabs(u_eq);  // (21)
  y[0] = port == kRho ? rho : u_eq + rho * switching(ctx, s);
}

void DelayRobustSMC::initialize(EventContext& ctx) const { init_switching(ctx, surface(ctx).s); }

}  // namespace blocksim

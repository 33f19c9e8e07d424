#include "blocksim/blocks/sliding_mode_controller.hpp"

#include <algorithm>
#include <cmath>

#include "support.hpp"

namespace blocksim {

namespace {
// Relative hysteresis of the ideal sign's switching function (see the header).
constexpr double kHysteresis = 1e-14;
}  // namespace

// --- SlidingModeBase ---

SlidingModeBase::SlidingModeBase(double boundary) : boundary_(boundary) {
  declare_no_time_events();
  if (ideal()) {
    add_discrete_states({1.0});
    add_zero_crossing("sign");
  } else {
    add_zero_crossing("layer_upper");
    add_zero_crossing("layer_lower");
  }
}

double SlidingModeBase::switching(const Context& ctx, double s) const {
  if (ideal()) return ctx.xd()[0];
  return std::clamp(s / boundary_, -1.0, 1.0);
}

double SlidingModeBase::switching_slope(double s) const {
  if (ideal()) return 0.0;  // the mode
  const double r = s / boundary_;
  return r < -1.0 || 1.0 < r ? 0.0 : 1.0 / boundary_;  // std::clamp's branches
}

void SlidingModeBase::init_switching(EventContext& ctx, double s) const {
  if (ideal()) ctx.xd_mut()[0] = s >= 0.0 ? 1.0 : -1.0;
}

void SlidingModeBase::calc_zero_crossings(const Context& ctx, double* g) const {
  const Surface sf = surface(ctx);
  if (ideal()) {
    g[0] = sf.s + ctx.xd()[0] * kHysteresis * sf.scale;
  } else {
    g[0] = sf.s - boundary_;
    g[1] = sf.s + boundary_;
  }
}

void SlidingModeBase::on_zero_crossing(int, bool rising, EventContext& ctx) const {
  // sat() is evaluated from S itself; its corner crossings only stop and restart the solver.
  if (ideal()) ctx.xd_mut()[0] = rising ? 1.0 : -1.0;
}

// --- SlidingModeController ---

const ParamTable<SlidingModeController::Params>& SlidingModeController::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("w_n", &Params::w_n, "rad/s", "natural frequency of the inner loop model (2)",
                  check::positive())
          .required()
          .number("zeta", &Params::zeta, "", "damping ratio of the inner loop model (2)",
                  check::nonnegative())
          .required()
          .number("lambda", &Params::lambda, "1/s", "slope of the sliding line S = e' + lambda e",
                  check::positive())
          .required()
          .number("rho", &Params::rho, "", "switching gain, an upper bound of |v| (units of u)",
                  check::nonnegative())
          .number("boundary", &Params::boundary, "",
                  "boundary layer width in S (0: ideal sign, chatters)", check::nonnegative())
          .number("tau", &Params::tau, "s",
                  "time constant of the filtered derivative of y (used when y_dot is unconnected)",
                  check::positive());
  return t;
}

SlidingModeController::SlidingModeController(const Params& p)
    : SlidingModeBase(p.boundary),
      p_(p),
      k_edot_((2.0 * p.zeta * p.w_n - p.lambda) / (p.w_n * p.w_n)) {
  add_input("y_ref");
  add_input("y");
  add_input("y_dot", 1, true);
  add_input("yref_dot", 1, true);
  add_input("yref_ddot", 1, true);
  add_output("u", 1, Feedthrough::all());
  add_output("S", 1, Feedthrough::inputs({kYRef, kY, kYDot, kYRefDot}));
  add_output("e", 1, Feedthrough::inputs({kYRef, kY}));
  add_output("e_dot", 1, Feedthrough::inputs({kY, kYDot, kYRefDot}));
  add_states({0.0});  // z of the derivative filter; set to y(t0) in initialize()
  const int all[] = {kYRef, kY, kYDot, kYRefDot, kYRefDDot};
  declare_partial(Of::output(kU), Wrt::state(0));
  for (int q : all) declare_partial(Of::output(kU), Wrt::input(q));
  declare_partial(Of::output(kS), Wrt::state(0));
  for (int q : {kYRef, kY, kYDot, kYRefDot}) declare_partial(Of::output(kS), Wrt::input(q));
  for (int q : {kYRef, kY}) declare_partial(Of::output(kE), Wrt::input(q));
  declare_partial(Of::output(kEDot), Wrt::state(0));
  for (int q : {kY, kYDot, kYRefDot}) declare_partial(Of::output(kEDot), Wrt::input(q));
  declare_partial(Of::derivative(0), Wrt::state(0));
  declare_partial(Of::derivative(0), Wrt::input(kY));
  provide_partials();
  pattern_ = jacobian_pattern();
}

void SlidingModeController::calc_partials(const Context& ctx, double* values) const {
  // Local columns: z, then the inputs y_ref, y, y_dot, yref_dot, yref_ddot.
  constexpr int kZ = 0, kIn = 1;
  const bool filtered = !ctx.connected(kYDot);
  double dydot[6] = {}, de[6] = {}, dedot[6] = {}, ds[6] = {}, du[6] = {};
  if (filtered) {
    dydot[kZ] = -1.0 / p_.tau;
    dydot[kIn + kY] = 1.0 / p_.tau;
  } else {
    dydot[kIn + kYDot] = 1.0;
  }
  de[kIn + kYRef] = 1.0;
  de[kIn + kY] = -1.0;
  const Errors r = errors(ctx);
  const double sw = p_.rho * switching_slope(r.s);
  const double w2 = p_.w_n * p_.w_n;
  for (int c = 0; c < 6; ++c) {
    dedot[c] = (c == kIn + kYRefDot ? 1.0 : 0.0) - dydot[c];
    ds[c] = dedot[c] + p_.lambda * de[c];
    du[c] = -k_edot_ * dedot[c] - de[c] + sw * ds[c];
  }
  du[kIn + kYRefDDot] += 1.0 / w2;
  du[kIn + kYRefDot] += 2.0 * p_.zeta / p_.w_n;
  du[kIn + kYRef] += 1.0;
  support::LocalJacobian J = {};  // rows dz, u, S, e, e_dot
  for (int c = 0; c < 6; ++c) {
    J[1 + kU][c] = du[c];
    J[1 + kS][c] = ds[c];
    J[1 + kE][c] = de[c];
    J[1 + kEDot][c] = dedot[c];
  }
  if (filtered) {
    J[0][kZ] = -1.0 / p_.tau;
    J[0][kIn + kY] = 1.0 / p_.tau;
  }
  support::scatter(J, pattern_, 1, values);
}

SlidingModeController::Errors SlidingModeController::errors(const Context& ctx) const {
  const double y = ctx.in(kY), z = ctx.x()[0];
  const double y_dot = ctx.connected(kYDot) ? ctx.in(kYDot) : (y - z) / p_.tau;
  const double y_ref = ctx.in(kYRef), yref_dot = ctx.in(kYRefDot);
  Errors r;
  r.e = y_ref - y;
  r.e_dot = yref_dot - y_dot;
  r.s = r.e_dot + p_.lambda * r.e;
  return r;
}

SlidingModeBase::Surface SlidingModeController::surface(const Context& ctx) const {
  const Errors r = errors(ctx);
  return {r.s, std::fabs(r.e_dot) + p_.lambda * std::fabs(r.e)};
}

void SlidingModeController::calc_output(const Context& ctx, int port, double* y) const {
  const Errors r = errors(ctx);
  switch (port) {
    case kU: {
      const double w2 = p_.w_n * p_.w_n;
      const double phi_ref =
          (ctx.in(kYRefDDot) + 2.0 * p_.zeta * p_.w_n * ctx.in(kYRefDot) + w2 * ctx.in(kYRef)) / w2;
      y[0] = phi_ref - k_edot_ * r.e_dot - r.e + p_.rho * switching(ctx, r.s);
      break;
    }
    case kS:
      y[0] = r.s;
      break;
    case kE:
      y[0] = r.e;
      break;
    default:
      y[0] = r.e_dot;
  }
}

void SlidingModeController::calc_derivatives(const Context& ctx, double* dx) const {
  const double y = ctx.in(kY), z = ctx.x()[0];
  dx[0] = ctx.connected(kYDot) ? 0.0 : (y - z) / p_.tau;
}

void SlidingModeController::initialize(EventContext& ctx) const {
  ctx.x_mut()[0] = ctx.in(kY);
  init_switching(ctx, errors(ctx).s);
}

}  // namespace blocksim

#include "blocksim/blocks/pid.hpp"

#include <algorithm>
#include <cmath>

#include "support.hpp"

namespace blocksim {

const ParamTable<Pid::Params>& Pid::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("kp", &Params::kp, "", "proportional gain")
          .number("ki", &Params::ki, "1/s", "integral gain")
          .number("kd", &Params::kd, "s", "derivative gain")
          .number("n", &Params::n, "rad/s", "derivative filter coefficient N", check::positive())
          .number("tf", &Params::tf, "s", "derivative filter time constant (> 0 overrides n)",
                  check::nonnegative())
          .number("b", &Params::b, "", "setpoint weight of the proportional term")
          .number("c", &Params::c, "", "setpoint weight of the derivative term")
          .number("u_min", &Params::u_min, "", "lower output limit", check::extended())
          .number("u_max", &Params::u_max, "", "upper output limit", check::extended())
          .string("anti_windup", &Params::anti_windup, "integrator anti-windup method",
                  check::one_of({"none", "clamping", "back_calculation"}))
          .number("kb", &Params::kb, "1/s", "back-calculation gain", check::nonnegative())
          .number("kt", &Params::kt, "1/s", "clamping: rate at which x_i tracks a limit",
                  check::positive())
          .number("i0", &Params::i0, "", "initial value of the integral term")
          .string("input", &Params::input, "inputs r and y, or one error input e",
                  check::one_of({"reference_measurement", "error"}))
          .number("sample_time", &Params::sample_time, "s", "0: continuous; > 0: discrete",
                  check::nonnegative());
  return t;
}

Pid::Pid(const Params& p) : p_(p) {
  declare_no_time_events();
  if (!(p.u_min < p.u_max))
    throw ParamError("u_max", "must be greater than u_min", "the output range is empty");
  n_ = p.tf > 0 ? 1.0 / p.tf : p.n;
  windup_ = p.anti_windup == "clamping"           ? Windup::Clamping
            : p.anti_windup == "back_calculation" ? Windup::BackCalculation
                                                  : Windup::None;
  error_input_ = p.input == "error";
  discrete_ = p.sample_time > 0;
  has_d_ = p.kd != 0.0;
  limited_ = std::isfinite(p.u_min) || std::isfinite(p.u_max);
  if (error_input_) {
    add_input("e");
  } else {
    add_input("r");
    add_input("y");
  }
  if (discrete_) {
    add_output("u", 1, Feedthrough::none());  // held between hits, updated at each hit
    add_discrete_states({p.i0, 0.0, 0.0});    // I, F, u
    add_sample_time(p.sample_time);
    provide_partials();  // u is a discrete state: no continuous dependence
    return;
  }
  const bool feeds = p.kp != 0.0 || has_d_;
  add_output("u", 1, feeds ? Feedthrough::all() : Feedthrough::none());
  add_states({p.i0});
  if (has_d_) add_states({0.0});
  // Stop the solver exactly where the output enters or leaves a limit. Not with clamping: there
  // the integrator may slide along the limit (a Filippov regime) and events would chatter, so
  // the switch is left to the solver's error control, as Simulink does.
  if (limited_ && windup_ != Windup::Clamping) {
    add_zero_crossing("upper");
    add_zero_crossing("lower");
  }
  const int nx = has_d_ ? 2 : 1, nu = error_input_ ? 1 : 2;
  for (int j = 0; j < nx; ++j) declare_partial(Of::output(0), Wrt::state(j));
  if (feeds)
    for (int q = 0; q < nu; ++q) declare_partial(Of::output(0), Wrt::input(q));
  if (windup_ != Windup::None)
    for (int j = 0; j < nx; ++j) declare_partial(Of::derivative(0), Wrt::state(j));
  for (int q = 0; q < nu; ++q) declare_partial(Of::derivative(0), Wrt::input(q));
  if (has_d_) {
    declare_partial(Of::derivative(1), Wrt::state(1));
    for (int q = 0; q < nu; ++q) declare_partial(Of::derivative(1), Wrt::input(q));
  }
  provide_partials();
  pattern_ = jacobian_pattern();
}

Pid::Errors Pid::errors(const Context& ctx) const {
  if (error_input_) {
    const double e = ctx.in(0);
    return {e, e, e};
  }
  const double r = ctx.in(0), y = ctx.in(1);
  return {r - y, p_.b * r - y, p_.c * r - y};
}

double Pid::saturate(double v) const { return std::min(std::max(v, p_.u_min), p_.u_max); }

double Pid::integrator_rate(double e, double v) const {
  const double rate = p_.ki * e;
  switch (windup_) {
    case Windup::None:
      return rate;
    case Windup::Clamping:
      // The integral term x_i may not push v past a limit: with L = x_i + (u_max - v) the value
      // of x_i that puts v on the limit, x_i' = min(rate, max(0, kt (L - x_i))) for rate > 0
      // (mirrored for rate < 0). Continuous in the state, so the solver can slide along a limit
      // (x_i tracks L, v stays within kt^-1 L' of u_max) without events or chattering.
      if (rate > 0) return std::min(rate, std::max(0.0, p_.kt * (p_.u_max - v)));
      if (rate < 0) return std::max(rate, std::min(0.0, p_.kt * (p_.u_min - v)));
      return 0.0;
    case Windup::BackCalculation:
      return rate + p_.kb * (saturate(v) - v);
  }
  return rate;
}

void Pid::calc_output(const Context& ctx, int, double* y) const {
  if (discrete_) {
    y[0] = ctx.xd()[2];
    return;
  }
  const Errors er = errors(ctx);
  const double* x = ctx.x();
  const double d = has_d_ ? p_.kd * n_ * (er.ed - x[1]) : 0.0;
  y[0] = saturate(p_.kp * er.ep + x[0] + d);
}

void Pid::calc_derivatives(const Context& ctx, double* dx) const {
  const Errors er = errors(ctx);
  const double* x = ctx.x();
  const double d = has_d_ ? p_.kd * n_ * (er.ed - x[1]) : 0.0;
  const double v = p_.kp * er.ep + x[0] + d;
  dx[0] = integrator_rate(er.e, v);
  if (has_d_) dx[1] = n_ * (er.ed - x[1]);
}

void Pid::calc_zero_crossings(const Context& ctx, double* g) const {  // limited_, no clamping
  const Errors er = errors(ctx);
  const double* x = ctx.x();
  const double d = has_d_ ? p_.kd * n_ * (er.ed - x[1]) : 0.0;
  const double v = p_.kp * er.ep + x[0] + d;
  g[0] = std::isfinite(p_.u_max) ? v - p_.u_max : 1.0;
  g[1] = std::isfinite(p_.u_min) ? v - p_.u_min : 1.0;
}

// Rows of the local Jacobian: dx_i, dx_f, u; columns: x_i, x_f, then the inputs. Each branch of
// saturate() and integrator_rate() is differentiated as it is taken there.
void Pid::calc_partials(const Context& ctx, double* values) const {
  const int nx = has_d_ ? 2 : 1, nu = error_input_ ? 1 : 2;
  // d(e, e_p, e_d)/d(input q), local columns nx + q.
  double de[2] = {0.0, 0.0}, dep[2] = {0.0, 0.0}, ded[2] = {0.0, 0.0};
  if (error_input_) {
    de[0] = dep[0] = ded[0] = 1.0;
  } else {
    de[0] = 1.0, dep[0] = p_.b, ded[0] = p_.c;  // r
    de[1] = dep[1] = ded[1] = -1.0;             // y
  }
  const Errors er = errors(ctx);
  const double* x = ctx.x();
  const double d = has_d_ ? p_.kd * n_ * (er.ed - x[1]) : 0.0;
  const double v = p_.kp * er.ep + x[0] + d;
  const int ncol = nx + nu;
  double dv[4] = {1.0, has_d_ ? -p_.kd * n_ : 0.0, 0.0, 0.0};  // dv by local column
  for (int q = 0; q < nu; ++q) dv[nx + q] = p_.kp * dep[q] + (has_d_ ? p_.kd * n_ * ded[q] : 0.0);
  support::LocalJacobian J = {};
  const double sat_slope = v < p_.u_min || v > p_.u_max ? 0.0 : 1.0;
  for (int c = 0; c < ncol; ++c) J[nx][c] = sat_slope * dv[c];
  // dx_i: rate = ki e
  double drate[4] = {0.0, 0.0, 0.0, 0.0};
  for (int q = 0; q < nu; ++q) drate[nx + q] = p_.ki * de[q];
  const double rate = p_.ki * er.e;
  for (int c = 0; c < ncol; ++c) {
    double g = drate[c];
    switch (windup_) {
      case Windup::None:
        break;
      case Windup::Clamping:
        if (rate > 0) {
          const double lim = p_.kt * (p_.u_max - v);
          g = rate <= std::max(0.0, lim) ? drate[c] : (lim > 0.0 ? -p_.kt * dv[c] : 0.0);
        } else if (rate < 0) {
          const double lim = p_.kt * (p_.u_min - v);
          g = rate >= std::min(0.0, lim) ? drate[c] : (lim < 0.0 ? -p_.kt * dv[c] : 0.0);
        } else {
          g = 0.0;
        }
        break;
      case Windup::BackCalculation:
        g = drate[c] + p_.kb * (sat_slope - 1.0) * dv[c];
        break;
    }
    J[0][c] = g;
  }
  if (has_d_) {
    J[1][1] = -n_;
    for (int q = 0; q < nu; ++q) J[1][nx + q] = n_ * ded[q];
  }
  support::scatter(J, pattern_, nx, values);
}

// Forward Euler form: clamping stops the integration outright while v is past a limit.
double Pid::discrete_rate(double e, double v) const {
  const double rate = p_.ki * e;
  if (windup_ == Windup::Clamping && ((v >= p_.u_max && rate > 0) || (v <= p_.u_min && rate < 0)))
    return 0.0;
  if (windup_ == Windup::BackCalculation) return rate + p_.kb * (saturate(v) - v);
  return rate;
}

void Pid::on_sample_hit(int, EventContext& ctx) const {
  const Errors er = errors(ctx);
  double* s = ctx.xd_mut();  // I, F, u
  const double T = p_.sample_time;
  const double d = has_d_ ? p_.kd * n_ * (er.ed - s[1]) : 0.0;
  const double v = p_.kp * er.ep + s[0] + d;
  s[2] = saturate(v);
  s[0] += T * discrete_rate(er.e, v);
  if (has_d_) s[1] += T * n_ * (er.ed - s[1]);
}

}  // namespace blocksim

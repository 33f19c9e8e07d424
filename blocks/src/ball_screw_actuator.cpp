#include "blocksim/blocks/ball_screw_actuator.hpp"

#include <algorithm>
#include <cmath>

#include "support.hpp"

namespace blocksim {

namespace {
ParamCheck positive_or_inf() {
  ParamCheck c = check::positive();
  c.allow_infinite = true;
  return c;
}
}  // namespace

const ParamTable<BallScrewActuator::Params>& BallScrewActuator::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("k_a", &Params::k_a, "A/V", "voltage-to-current amplifier gain K_a",
                  check::positive())
          .number("k_i", &Params::k_i, "N/A", "motor torque constant K_i", check::positive())
          .number("k_m", &Params::k_m, "", "gear ratio of the ball screw K_m (x' = K_m w)",
                  check::positive())
          .number("b_m", &Params::b_m, "N m s", "viscous damping coefficient B_m",
                  check::nonnegative())
          .number("j_m", &Params::j_m, "kg m^2", "moment of inertia J_m", check::positive())
          .number("x0", &Params::x0, "", "initial position x(t0)")
          .number("w0", &Params::w0, "rad/s", "initial motor speed w(t0)")
          .number("v_max", &Params::v_max, "V", "voltage saturation |V| <= v_max (inf: none)",
                  positive_or_inf());
  return t;
}

BallScrewActuator::BallScrewActuator(const Params& p) : p_(p), k_torque_(p.k_a * p.k_i) {
  declare_no_time_events();
  add_input("V");
  add_input("load", 1, true);
  add_output("position", 1, Feedthrough::none());
  add_output("velocity", 1, Feedthrough::none());
  add_output("torque", 1, Feedthrough::inputs({kVoltage}));
  add_states({p.x0, p.w0});
  if (std::isfinite(p.v_max)) {
    add_zero_crossing("v_upper");
    add_zero_crossing("v_lower");
  }
  declare_partial(Of::output(kPosition), Wrt::state(0));
  declare_partial(Of::output(kVelocity), Wrt::state(1));
  declare_partial(Of::output(kTorque), Wrt::input(kVoltage));
  declare_partial(Of::derivative(0), Wrt::state(1));
  declare_partial(Of::derivative(1), Wrt::state(1));
  declare_partial(Of::derivative(1), Wrt::input(kVoltage));
  declare_partial(Of::derivative(1), Wrt::input(kLoad));
  provide_partials();
  pattern_ = jacobian_pattern();
}

void BallScrewActuator::calc_partials(const Context& ctx, double* values) const {
  // std::clamp's branches: the slope of sat(V) is 0 strictly outside [-v_max, v_max].
  const double v = ctx.in(kVoltage);
  const double dtorque = v < -p_.v_max || p_.v_max < v ? 0.0 : k_torque_;
  support::LocalJacobian J = {};  // rows dx, dw, position, velocity, torque; columns x, w, V, load
  J[2][0] = 1.0;
  J[3][1] = p_.k_m;
  J[4][2] = dtorque;
  J[0][1] = p_.k_m;
  J[1][1] = -p_.b_m / p_.j_m;
  J[1][2] = dtorque / p_.j_m;
  J[1][3] = -1.0 / p_.j_m;
  support::scatter(J, pattern_, 2, values);
}

double BallScrewActuator::torque(const Context& ctx) const {
  return k_torque_ * std::clamp(ctx.in(kVoltage), -p_.v_max, p_.v_max);
}

void BallScrewActuator::calc_output(const Context& ctx, int port, double* y) const {
  switch (port) {
    case kPosition:
      y[0] = ctx.x()[0];
      break;
    case kVelocity:
      y[0] = p_.k_m * ctx.x()[1];
      break;
    default:
      y[0] = torque(ctx);
  }
}

void BallScrewActuator::calc_derivatives(const Context& ctx, double* dx) const {
  const double w = ctx.x()[1];
  dx[0] = p_.k_m * w;
  const double load = ctx.in(kLoad);
  dx[1] = (torque(ctx) - load - p_.b_m * w) / p_.j_m;
}

void BallScrewActuator::calc_zero_crossings(const Context& ctx, double* g) const {
  const double v = ctx.in(kVoltage);
  g[0] = v - p_.v_max;
  g[1] = v + p_.v_max;
}

}  // namespace blocksim

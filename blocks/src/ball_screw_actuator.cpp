#include "blocksim/blocks/ball_screw_actuator.hpp"

#include <algorithm>
#include <cmath>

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

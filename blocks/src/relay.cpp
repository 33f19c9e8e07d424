#include "blocksim/blocks/relay.hpp"

#include <vector>

#include "blocksim/blocks/switching.hpp"
#include "blocksim/errors.hpp"

namespace blocksim {

const ParamTable<Relay::Params>& Relay::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("on_point", &Params::on_point, "", "the relay switches on when u >= on_point")
          .number("off_point", &Params::off_point, "",
                  "the relay switches off when u <= off_point (<= on_point)")
          .number("on_value", &Params::on_value, "", "output while on")
          .number("off_value", &Params::off_value, "", "output while off")
          .boolean("initial_on", &Params::initial_on,
                   "state at the start when off_point < u < on_point")
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Relay::Relay(const Params& p) : p_(p) {
  if (!(p.off_point <= p.on_point))
    throw ParamError("off_point",
                     "must be <= on_point = " + format_number(p.on_point) + ", got " +
                         format_number(p.off_point),
                     "the relay switches on at on_point and off at the lower off_point");
  add_input("u", p_.width);
  add_output("y", p_.width);
  add_discrete_states(std::vector<double>(p_.width, p_.initial_on ? 1.0 : 0.0));
  for (int k = 0; k < p_.width; ++k) {
    add_zero_crossing(switching::element_name("on", k, p_.width));
    add_zero_crossing(switching::element_name("off", k, p_.width));
  }
  provide_partials();  // y is a function of the state alone
}

// The hysteresis rule: 1 (on) or 0 (off) for input u in state `on`.
double Relay::state_for(double u, double on) const {
  if (u >= p_.on_point) return 1.0;
  if (u <= p_.off_point) return 0.0;
  return on;
}

void Relay::calc_output(const Context& ctx, int, double* y) const {
  const double* on = ctx.xd();
  for (int k = 0; k < p_.width; ++k) y[k] = on[k] != 0.0 ? p_.on_value : p_.off_value;
}

// While off only "on" can fire (u rising past on_point), while on only "off" (u falling past
// off_point). The state rule holds at u = on_point / off_point exactly (the refresh applies it),
// so the tie side is the current state's: a root is reported once u is strictly past.
void Relay::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* on = ctx.xd();
  for (int k = 0; k < p_.width; ++k) {
    const bool is_on = on[k] != 0.0;
    g[2 * k] = is_on ? 1.0 : switching::tie(u[k] - p_.on_point, -1.0);
    g[2 * k + 1] = is_on ? switching::tie(u[k] - p_.off_point, 1.0) : -1.0;
  }
}

void Relay::update_modes(EventContext& ctx, bool) const {
  const double* u = ctx.input(0);
  double* on = ctx.xd_mut();
  for (int k = 0; k < p_.width; ++k) on[k] = state_for(u[k], on[k]);
}

bool Relay::modes_stale(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* on = ctx.xd();
  bool stale = false;
  for (int k = 0; k < p_.width; ++k) stale = stale || state_for(u[k], on[k]) != on[k];
  return stale;
}

}  // namespace blocksim

#include "blocksim/blocks/pulse.hpp"

#include <cmath>

#include "support.hpp"

namespace blocksim {

const ParamTable<Pulse::Params>& Pulse::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("amplitude", &Params::amplitude, "", "output while high")
          .number("period", &Params::period, "s", "time between rising edges", check::positive())
          .number("duty", &Params::duty, "", "fraction of the period spent high",
                  check::range(0.0, 1.0))
          .number("phase_delay", &Params::phase_delay, "s", "time of the first rising edge",
                  check::nonnegative());
  return t;
}

Pulse::Pulse(const Params& p) : p_(p), high_(p.duty * p.period) {
  if (!(p.period > 0) || !std::isfinite(p.period))
    throw ParamError("period", "must be > 0, got " + format_number(p.period));
  if (!(p.duty >= 0 && p.duty <= 1))
    throw ParamError("duty", "must be in [0, 1], got " + format_number(p.duty),
                     "duty is a fraction of the period, not a percentage");
  if (!(p.phase_delay >= 0) || !std::isfinite(p.phase_delay))
    throw ParamError("phase_delay", "must be >= 0, got " + format_number(p.phase_delay));
  add_output("y", 1, Feedthrough::none());
  add_discrete_states({0.0});
}

double Pulse::edge_time(double n) const {
  if (p_.duty == 0.0) return kInfinity;
  if (p_.duty == 1.0) return n == 0.0 ? p_.phase_delay : kInfinity;
  const double k = std::floor(0.5 * n);
  const double rise = p_.phase_delay + k * p_.period;
  return n - 2.0 * k > 0.5 ? rise + high_ : rise;
}

double Pulse::edges_through(double t) const {
  if (t < p_.phase_delay || p_.duty == 0.0) return 0.0;
  if (p_.duty == 1.0) return 1.0;
  double k = std::floor((t - p_.phase_delay) / p_.period);
  while (k > 0.0 && edge_time(2.0 * k) > t) k -= 1.0;  // the quotient may round either way
  while (edge_time(2.0 * k + 2.0) <= t) k += 1.0;
  return edge_time(2.0 * k + 1.0) <= t ? 2.0 * k + 2.0 : 2.0 * k + 1.0;
}

void Pulse::calc_output(const Context& ctx, int, double* y) const {
  const double n = ctx.xd()[0];
  y[0] = std::fmod(n, 2.0) != 0.0 ? p_.amplitude : 0.0;
}

void Pulse::initialize(EventContext& ctx) const { ctx.xd_mut()[0] = edges_through(ctx.time()); }

double Pulse::next_time_event(const Context& ctx) const { return edge_time(ctx.xd()[0]); }

void Pulse::on_time_event(EventContext& ctx) const {
  double* n = ctx.xd_mut();
  n[0] += 1.0;
  while (edge_time(n[0]) <= ctx.time()) n[0] += 1.0;  // edges closer than rounding
}

}  // namespace blocksim

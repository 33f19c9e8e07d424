#include "blocksim/blocks/ramp.hpp"

namespace blocksim {

const ParamTable<Ramp::Params>& Ramp::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("slope", &Params::slope, "1/s", "rate of change from start_time on")
          .number("start_time", &Params::start_time, "s", "time at which the ramp starts")
          .number("initial_output", &Params::initial_output, "", "output before start_time");
  return t;
}

Ramp::Ramp(const Params& p) : p_(p) {
  add_output("y", 1, Feedthrough::none());
  add_discrete_states({0.0});
}

void Ramp::calc_output(const Context& ctx, int, double* y) const {
  y[0] = ctx.xd()[0] != 0.0 ? p_.initial_output + p_.slope * (ctx.time() - p_.start_time)
                            : p_.initial_output;
}

void Ramp::initialize(EventContext& ctx) const {
  ctx.xd_mut()[0] = ctx.time() >= p_.start_time ? 1.0 : 0.0;
}

double Ramp::next_time_event(const Context& ctx) const {
  return ctx.xd()[0] != 0.0 ? kInfinity : p_.start_time;
}

void Ramp::on_time_event(EventContext& ctx) const { ctx.xd_mut()[0] = 1.0; }

}  // namespace blocksim

#include "blocksim/blocks/step.hpp"

namespace blocksim {

const ParamTable<Step::Params>& Step::param_table() {
  static const auto t = ParamTable<Params>()
                            .number("time", &Params::time, "s", "step time")
                            .number("initial", &Params::initial, "", "value before the step")
                            .number("final", &Params::final, "", "value from the step on");
  return t;
}

Step::Step(const Params& p) : p_(p) {
  add_output("y", 1, Feedthrough::none());
  add_discrete_states({0.0});
}

void Step::calc_output(const Context& ctx, int, double* y) const {
  y[0] = ctx.xd()[0] != 0.0 ? p_.final : p_.initial;
}

void Step::initialize(EventContext& ctx) const {
  ctx.xd_mut()[0] = ctx.time() >= p_.time ? 1.0 : 0.0;
}

double Step::next_time_event(const Context& ctx) const {
  return ctx.xd()[0] != 0.0 ? kInfinity : p_.time;
}

void Step::on_time_event(EventContext& ctx) const { ctx.xd_mut()[0] = 1.0; }

}  // namespace blocksim

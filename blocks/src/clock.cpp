#include "blocksim/blocks/clock.hpp"

namespace blocksim {

const ParamTable<Clock::Params>& Clock::param_table() {
  static const auto t = ParamTable<Params>();
  return t;
}

Clock::Clock(const Params&) {
  declare_no_time_events();
  add_output("y", 1, Feedthrough::none());
  provide_partials();  // y = t depends on no state or input
}

void Clock::calc_output(const Context& ctx, int, double* y) const { y[0] = ctx.time(); }

}  // namespace blocksim

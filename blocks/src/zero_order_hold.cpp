#include "blocksim/blocks/zero_order_hold.hpp"

#include <vector>

namespace blocksim {

// Discrete states: held[0..w).
const ParamTable<ZeroOrderHold::Params>& ZeroOrderHold::param_table() {
  static const auto t = sampled_param_table("output before the first hit");
  return t;
}

ZeroOrderHold::ZeroOrderHold(const Params& p) : width_(p.width) {
  declare_no_time_events();
  // sample_time, offset and width are checked by add_input / add_sample_time.
  add_input("u", width_);
  add_output("y", width_, Feedthrough::none());
  add_discrete_states(std::vector<double>(width_, p.initial));
  add_sample_time(p.sample_time, p.offset);
  provide_partials();  // the output is a discrete state: no continuous dependence
}

void ZeroOrderHold::calc_output(const Context& ctx, int, double* y) const {
  const double* held = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = held[k];
}

void ZeroOrderHold::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* xd = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) xd[k] = u[k];
}

}  // namespace blocksim

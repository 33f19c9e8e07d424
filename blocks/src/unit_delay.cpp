#include "blocksim/blocks/unit_delay.hpp"

#include <vector>

namespace blocksim {

// Discrete states: out[0..w), stored[w..2w).
const ParamTable<UnitDelay::Params>& UnitDelay::param_table() {
  static const auto t = sampled_param_table("output until the second hit");
  return t;
}

UnitDelay::UnitDelay(const Params& p) : width_(p.width) {
  declare_no_time_events();
  // sample_time, offset and width are checked by add_input / add_sample_time.
  add_input("u", width_);
  add_output("y", width_, Feedthrough::none());
  add_discrete_states(std::vector<double>(2 * width_, p.initial));
  add_sample_time(p.sample_time, p.offset);
  provide_partials();  // the output is a discrete state: no continuous dependence
}

void UnitDelay::calc_output(const Context& ctx, int, double* y) const {
  const double* out = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = out[k];
}

void UnitDelay::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* xd = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) {
    xd[k] = xd[width_ + k];  // the output becomes the input stored at the previous hit
    xd[width_ + k] = u[k];
  }
}

}  // namespace blocksim

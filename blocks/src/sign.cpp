#include "blocksim/blocks/sign.hpp"

namespace blocksim {

const ParamTable<Sign::Params>& Sign::param_table() {
  static const auto t =
      ParamTable<Params>().integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

// Both switching points at 0, u = 0 the mode 0 of its own: "positive" watches u leaving 0 upward
// (or passing it) while the mode is <= 0, "negative" watches it leaving downward while >= 0.
Sign::Sign(const Params& p)
    : PiecewiseBlock(p.width, {0.0, 0.0, "negative", "positive", Ties::Middle}) {
  provide_partials();  // y is the mode: it depends on nothing continuously
}

void Sign::calc_output(const Context& ctx, int, double* y) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k];
}

}  // namespace blocksim

#include "blocksim/blocks/abs.hpp"

namespace blocksim {

const ParamTable<Abs::Params>& Abs::param_table() {
  static const auto t =
      ParamTable<Params>().integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

// One switching point at 0 with one zero crossing, "zero"; mode +1 (u >= 0) or -1, never 0: the
// initial mode +1 is kept at u = 0.
Abs::Abs(const Params& p) : PiecewiseBlock(p.width, {0.0, 0.0, nullptr, "zero", Ties::Keep, 1.0}) {
  declare_diagonal(Of::output(0), Wrt::input(0), width_);
  provide_partials();
}

void Abs::calc_partials(const Context& ctx, double* values) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) values[k] = m[k];
}

void Abs::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k] * u[k];
}

}  // namespace blocksim

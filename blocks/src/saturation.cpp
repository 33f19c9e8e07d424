#include "blocksim/blocks/saturation.hpp"

#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim {
namespace {
PiecewiseBlock::Switching limits(const Saturation::Params& p) {
  if (std::isnan(p.lower) || std::isnan(p.upper) || !(p.lower < p.upper))
    throw ParamError("upper",
                     "must be greater than lower = " + format_number(p.lower) + ", got " +
                         format_number(p.upper),
                     "use -inf / inf for a one-sided limit");
  return {p.lower, p.upper, "lower", "upper"};  // an infinite limit has no zero crossing
}
}  // namespace

const ParamTable<Saturation::Params>& Saturation::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("lower", &Params::lower, "", "lower limit (-inf: none)", check::extended())
          .number("upper", &Params::upper, "", "upper limit (inf: none)", check::extended())
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Saturation::Saturation(const Params& p) : PiecewiseBlock(p.width, limits(p)) {
  declare_diagonal(Of::output(0), Wrt::input(0), width_);
  provide_partials();
}

void Saturation::calc_partials(const Context& ctx, double* values) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) values[k] = m[k] == 0.0 ? 1.0 : 0.0;
}

void Saturation::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k] > 0 ? hi_ : (m[k] < 0 ? lo_ : u[k]);
}

}  // namespace blocksim

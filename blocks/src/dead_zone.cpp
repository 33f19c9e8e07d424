#include "blocksim/blocks/dead_zone.hpp"

#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim {
namespace {
PiecewiseBlock::Switching edges(const DeadZone::Params& p) {
  if (!std::isfinite(p.start))
    throw ParamError("start", "must be finite, got " + format_number(p.start));
  if (!std::isfinite(p.end)) throw ParamError("end", "must be finite, got " + format_number(p.end));
  if (!(p.start <= p.end))
    throw ParamError(
        "end", "must be >= start = " + format_number(p.start) + ", got " + format_number(p.end));
  return {p.start, p.end, "start", "end"};
}
}  // namespace

const ParamTable<DeadZone::Params>& DeadZone::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("start", &Params::start, "", "lower edge of the dead zone")
          .number("end", &Params::end, "", "upper edge of the dead zone (>= start)")
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

DeadZone::DeadZone(const Params& p) : PiecewiseBlock(p.width, edges(p)) {
  declare_diagonal(Of::output(0), Wrt::input(0), width_);
  provide_partials();
}

void DeadZone::calc_partials(const Context& ctx, double* values) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) values[k] = m[k] > 0 || m[k] < 0 ? 1.0 : 0.0;
}

void DeadZone::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k] > 0 ? u[k] - hi_ : (m[k] < 0 ? u[k] - lo_ : 0.0);
}

}  // namespace blocksim

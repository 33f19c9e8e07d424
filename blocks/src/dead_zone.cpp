#include "blocksim/blocks/dead_zone.hpp"

#include <cmath>

#include "support.hpp"

namespace blocksim {

const ParamTable<DeadZone::Params>& DeadZone::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("start", &Params::start, "", "lower edge of the dead zone")
          .number("end", &Params::end, "", "upper edge of the dead zone (>= start)")
          .integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}

DeadZone::DeadZone(const Params& p) : start_(p.start), end_(p.end), width_(p.width) {
  if (!std::isfinite(start_))
    throw ParamError("start", "must be finite, got " + format_number(start_));
  if (!std::isfinite(end_)) throw ParamError("end", "must be finite, got " + format_number(end_));
  if (!(start_ <= end_))
    throw ParamError(
        "end", "must be >= start = " + format_number(start_) + ", got " + format_number(end_));
  if (width_ < 1) throw ParamError("width", "must be >= 1, got " + std::to_string(width_));
  add_input("u", width_);
  add_output("y", width_);
  add_discrete_states(std::vector<double>(width_, 0.0));
  for (int k = 0; k < width_; ++k) {
    add_zero_crossing(support::element_name("end", k, width_));
    add_zero_crossing(support::element_name("start", k, width_));
  }
}

void DeadZone::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k] > 0 ? u[k] - end_ : (m[k] < 0 ? u[k] - start_ : 0.0);
}

void DeadZone::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) {
    g[2 * k] = support::tie(u[k] - end_, m[k] > 0 ? 1.0 : -1.0);
    g[2 * k + 1] = support::tie(u[k] - start_, m[k] < 0 ? -1.0 : 1.0);
  }
}

void DeadZone::on_zero_crossing(int index, bool, EventContext& ctx) const {
  const int k = index / 2;
  double* m = ctx.xd_mut();
  m[k] = support::three_way(ctx.input(0)[k], start_, end_, static_cast<int>(m[k]));
}

void DeadZone::initialize(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = support::three_way(u[k], start_, end_, 0);
}

double DeadZone::next_time_event(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k)
    if (!support::agrees(static_cast<int>(m[k]), u[k], start_, end_))
      return support::refresh_time(ctx.time());
  return kInfinity;
}

void DeadZone::on_time_event(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k)
    m[k] = support::three_way(u[k], start_, end_, static_cast<int>(m[k]));
}

}  // namespace blocksim

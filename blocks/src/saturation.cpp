#include "blocksim/blocks/saturation.hpp"

#include <cmath>

#include "support.hpp"

namespace blocksim {

const ParamTable<Saturation::Params>& Saturation::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("lower", &Params::lower, "", "lower limit (-inf: none)", check::extended())
          .number("upper", &Params::upper, "", "upper limit (inf: none)", check::extended())
          .integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}

Saturation::Saturation(const Params& p)
    : lower_(p.lower),
      upper_(p.upper),
      width_(p.width),
      has_lower_(std::isfinite(p.lower)),
      has_upper_(std::isfinite(p.upper)),
      per_((std::isfinite(p.lower) ? 1 : 0) + (std::isfinite(p.upper) ? 1 : 0)) {
  if (std::isnan(lower_) || std::isnan(upper_) || !(lower_ < upper_))
    throw ParamError(
        "upper",
        "must be greater than lower = " + format_number(lower_) + ", got " + format_number(upper_),
        "use -inf / inf for a one-sided limit");
  if (width_ < 1) throw ParamError("width", "must be >= 1, got " + std::to_string(width_));
  add_input("u", width_);
  add_output("y", width_);
  add_discrete_states(std::vector<double>(width_, 0.0));
  for (int k = 0; k < width_; ++k) {
    if (has_upper_) add_zero_crossing(support::element_name("upper", k, width_));
    if (has_lower_) add_zero_crossing(support::element_name("lower", k, width_));
  }
}

void Saturation::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k] > 0 ? upper_ : (m[k] < 0 ? lower_ : u[k]);
}

void Saturation::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) {
    double* gk = g + k * per_;
    if (has_upper_) *gk++ = support::tie(u[k] - upper_, m[k] > 0 ? 1.0 : -1.0);
    if (has_lower_) *gk = support::tie(u[k] - lower_, m[k] < 0 ? -1.0 : 1.0);
  }
}

void Saturation::on_zero_crossing(int index, bool, EventContext& ctx) const {
  const int k = index / per_;
  double* m = ctx.xd_mut();
  m[k] = support::three_way(ctx.input(0)[k], lower_, upper_, static_cast<int>(m[k]));
}

void Saturation::initialize(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = support::three_way(u[k], lower_, upper_, 0);
}

double Saturation::next_time_event(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k)
    if (!support::agrees(static_cast<int>(m[k]), u[k], lower_, upper_))
      return support::refresh_time(ctx.time());
  return kInfinity;
}

void Saturation::on_time_event(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k)
    m[k] = support::three_way(u[k], lower_, upper_, static_cast<int>(m[k]));
}

}  // namespace blocksim

#include "blocksim/blocks/abs.hpp"

#include "support.hpp"

namespace blocksim {
namespace {
// The branch for u, keeping the current one at u = 0.
double abs_mode(double u, double m) { return u > 0 ? 1.0 : (u < 0 ? -1.0 : m); }
}  // namespace

const ParamTable<Abs::Params>& Abs::param_table() {
  static const auto t =
      ParamTable<Params>().integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}

Abs::Abs(const Params& p) : width_(p.width) {
  if (width_ < 1) throw ParamError("width", "must be >= 1, got " + std::to_string(width_));
  add_input("u", width_);
  add_output("y", width_);
  add_discrete_states(std::vector<double>(width_, 1.0));
  for (int k = 0; k < width_; ++k) add_zero_crossing(support::element_name("zero", k, width_));
}

void Abs::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k] * u[k];
}

void Abs::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) g[k] = support::tie(u[k], m[k]);
}

void Abs::on_zero_crossing(int index, bool, EventContext& ctx) const {
  double* m = ctx.xd_mut();
  m[index] = abs_mode(ctx.input(0)[index], m[index]);
}

void Abs::initialize(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = abs_mode(u[k], 1.0);
}

double Abs::next_time_event(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k)
    if (m[k] * u[k] < 0) return support::refresh_time(ctx.time());
  return kInfinity;
}

void Abs::on_time_event(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = abs_mode(u[k], m[k]);
}

}  // namespace blocksim

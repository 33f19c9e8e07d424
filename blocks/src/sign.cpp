#include "blocksim/blocks/sign.hpp"

#include "support.hpp"

namespace blocksim {
namespace {
double sign_of(double u) { return u > 0 ? 1.0 : (u < 0 ? -1.0 : 0.0); }
}  // namespace

const ParamTable<Sign::Params>& Sign::param_table() {
  static const auto t =
      ParamTable<Params>().integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}

Sign::Sign(const Params& p) : width_(p.width) {
  if (width_ < 1) throw ParamError("width", "must be >= 1, got " + std::to_string(width_));
  add_input("u", width_);
  add_output("y", width_, Feedthrough::all());
  add_discrete_states(std::vector<double>(width_, 0.0));
  for (int k = 0; k < width_; ++k) {
    add_zero_crossing(support::element_name("positive", k, width_));
    add_zero_crossing(support::element_name("negative", k, width_));
  }
}

void Sign::calc_output(const Context& ctx, int, double* y) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = m[k];
}

void Sign::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) {
    // Unwatched functions are constants of the current side, so they never cross.
    g[2 * k] = m[k] <= 0 ? support::tie(u[k], -1.0) : 1.0;
    g[2 * k + 1] = m[k] >= 0 ? support::tie(u[k], 1.0) : -1.0;
  }
}

void Sign::on_zero_crossing(int index, bool, EventContext& ctx) const {
  const int k = index / 2;
  ctx.xd_mut()[k] = sign_of(ctx.input(0)[k]);
}

void Sign::initialize(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = sign_of(u[k]);
}

double Sign::next_time_event(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k)
    if (m[k] != sign_of(u[k])) return support::refresh_time(ctx.time());
  return kInfinity;
}

void Sign::on_time_event(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = sign_of(u[k]);
}

}  // namespace blocksim

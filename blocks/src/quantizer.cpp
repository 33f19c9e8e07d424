#include "blocksim/blocks/quantizer.hpp"

#include <cmath>
#include <vector>

#include "blocksim/blocks/switching.hpp"

namespace blocksim {
namespace {
// The rounding boundaries of level k as the switching points of the middle mode (0 = stay at k).
switching::Points boundaries(double k, double q) {
  return {(k - 0.5) * q, (k + 0.5) * q, switching::Ties::Keep};
}

// round(u / q), moved to the level whose boundaries (computed as above) contain u: u / q rounds,
// so just past (k - 1/2) q it may still give k, which would leave the mode on the wrong side.
double level_for(double u, double q) {
  double k = std::round(u / q);
  if (!(std::fabs(k) < 0x1p52)) return k;  // past 2^52 the levels are not all doubles
  while (u > (k + 0.5) * q) k += 1.0;
  while (u < (k - 0.5) * q) k -= 1.0;
  return k;
}
}  // namespace

const ParamTable<Quantizer::Params>& Quantizer::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("interval", &Params::interval, "", "quantization interval q", check::positive())
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Quantizer::Quantizer(const Params& p) : q_(p.interval), width_(p.width) {
  add_input("u", width_);
  add_output("y", width_);
  add_discrete_states(std::vector<double>(width_, 0.0));
  for (int k = 0; k < width_; ++k) {
    add_zero_crossing(switching::element_name("up", k, width_));
    add_zero_crossing(switching::element_name("down", k, width_));
  }
  provide_partials();  // y is piecewise constant
}

void Quantizer::calc_output(const Context& ctx, int, double* y) const {
  const double* level = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = level[k] * q_;
}

void Quantizer::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* level = ctx.xd();
  for (int k = 0; k < width_; ++k) g = boundaries(level[k], q_).zero_crossings(u[k], 0.0, g);
}

// keep: the current level stays while u is on or between its boundaries.
void Quantizer::update_modes(EventContext& ctx, bool keep) const {
  const double* u = ctx.input(0);
  double* level = ctx.xd_mut();
  for (int k = 0; k < width_; ++k)
    if (!keep || !boundaries(level[k], q_).agrees(0, u[k])) level[k] = level_for(u[k], q_);
}

bool Quantizer::modes_stale(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* level = ctx.xd();
  bool stale = false;
  for (int k = 0; k < width_ && !stale; ++k) stale = !boundaries(level[k], q_).agrees(0, u[k]);
  return stale;
}

}  // namespace blocksim

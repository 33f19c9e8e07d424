#include "blocksim/blocks/piecewise_block.hpp"

#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim {

PiecewiseBlock::PiecewiseBlock(int width, const Switching& s)
    : width_(width),
      lo_(s.lo),
      hi_(s.hi),
      points_{s.lo, s.hi, s.ties, s.lo_name != nullptr && std::isfinite(s.lo),
              s.hi_name != nullptr && std::isfinite(s.hi)},
      initial_mode_(s.initial_mode),
      per_(points_.crossings()) {
  check_port_width(width_);
  add_input("u", width_);
  add_output("y", width_);
  add_discrete_states(std::vector<double>(width_, initial_mode_));
  for (int k = 0; k < width_; ++k) {
    if (points_.watch_hi) add_zero_crossing(switching::element_name(s.hi_name, k, width_));
    if (points_.watch_lo) add_zero_crossing(switching::element_name(s.lo_name, k, width_));
  }
}

void PiecewiseBlock::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) g = points_.zero_crossings(u[k], m[k], g);
}

void PiecewiseBlock::on_zero_crossing(int index, bool, EventContext& ctx) const {
  const int k = index / per_;
  double* m = ctx.xd_mut();
  m[k] = points_.mode_for(ctx.input(0)[k], static_cast<int>(m[k]));
}

void PiecewiseBlock::initialize(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = points_.mode_for(u[k], static_cast<int>(initial_mode_));
}

double PiecewiseBlock::next_time_event(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k)
    if (!points_.agrees(static_cast<int>(m[k]), u[k])) return switching::refresh_time(ctx.time());
  return kInfinity;
}

void PiecewiseBlock::on_time_event(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = points_.mode_for(u[k], static_cast<int>(m[k]));
}

}  // namespace blocksim

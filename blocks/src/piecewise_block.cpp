#include "blocksim/blocks/piecewise_block.hpp"

#include <cmath>

#include "support.hpp"

namespace blocksim {

PiecewiseBlock::PiecewiseBlock(int width, const Switching& s)
    : width_(width),
      lo_(s.lo),
      hi_(s.hi),
      watch_lo_(s.lo_name != nullptr && std::isfinite(s.lo)),
      watch_hi_(s.hi_name != nullptr && std::isfinite(s.hi)),
      ties_(s.ties),
      initial_mode_(s.initial_mode),
      per_((watch_lo_ ? 1 : 0) + (watch_hi_ ? 1 : 0)) {
  if (width_ < 1) throw ParamError("width", "must be >= 1, got " + std::to_string(width_));
  add_input("u", width_);
  add_output("y", width_);
  add_discrete_states(std::vector<double>(width_, initial_mode_));
  for (int k = 0; k < width_; ++k) {
    if (watch_hi_) add_zero_crossing(support::element_name(s.hi_name, k, width_));
    if (watch_lo_) add_zero_crossing(support::element_name(s.lo_name, k, width_));
  }
}

// The mode for input u given the current mode m (kept on a tie under Ties::Keep).
int PiecewiseBlock::mode_for(double u, int m) const {
  return support::three_way(u, lo_, hi_, ties_ == Ties::Keep ? m : 0);
}

// False when mode m must be refreshed for input u (after a jump at another block's event).
bool PiecewiseBlock::agrees(int m, double u) const {
  return ties_ == Ties::Keep ? support::agrees(m, u, lo_, hi_) : m == mode_for(u, m);
}

void PiecewiseBlock::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  const bool middle = ties_ == Ties::Middle;
  for (int k = 0; k < width_; ++k) {
    double* gk = g + k * per_;
    // Under Ties::Middle an unwatched function is a constant of the current side: it never crosses.
    if (watch_hi_)
      *gk++ = middle && m[k] > 0 ? 1.0 : support::tie(u[k] - hi_, m[k] > 0 ? 1.0 : -1.0);
    if (watch_lo_)
      *gk = middle && m[k] < 0 ? -1.0 : support::tie(u[k] - lo_, m[k] < 0 ? -1.0 : 1.0);
  }
}

void PiecewiseBlock::on_zero_crossing(int index, bool, EventContext& ctx) const {
  const int k = index / per_;
  double* m = ctx.xd_mut();
  m[k] = mode_for(ctx.input(0)[k], static_cast<int>(m[k]));
}

void PiecewiseBlock::initialize(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = mode_for(u[k], static_cast<int>(initial_mode_));
}

double PiecewiseBlock::next_time_event(const Context& ctx) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k)
    if (!agrees(static_cast<int>(m[k]), u[k])) return support::refresh_time(ctx.time());
  return kInfinity;
}

void PiecewiseBlock::on_time_event(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = mode_for(u[k], static_cast<int>(m[k]));
}

}  // namespace blocksim

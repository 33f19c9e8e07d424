#include "blocksim/blocks/sign_mode_block.hpp"

#include <string>
#include <vector>

#include "blocksim/errors.hpp"

namespace blocksim {

SignModeBlock::SignModeBlock(int width, const Difference& d, const char* up, const char* down)
    : width_(width), d_(d), points_{0.0, 0.0, switching::Ties::Middle} {
  check_port_width(width_);
  add_discrete_states(std::vector<double>(width_, 0.0));
  for (int k = 0; k < width_; ++k) {
    add_zero_crossing(switching::element_name(up, k, width_));
    add_zero_crossing(switching::element_name(down, k, width_));
  }
}

double SignModeBlock::difference(const Context& ctx, int k) const {
  const double a = ctx.input(d_.plus_port)[k];
  return d_.minus_port < 0 ? a - d_.offset : a - ctx.input(d_.minus_port)[k];
}

void SignModeBlock::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) g = points_.zero_crossings(difference(ctx, k), m[k], g);
}

// Ties::Middle: the mode is the sign of d alone, whichever event asks.
void SignModeBlock::update_modes(EventContext& ctx, bool) const {
  double* m = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) m[k] = points_.mode_for(difference(ctx, k), 0);
}

bool SignModeBlock::modes_stale(const Context& ctx) const {
  const double* m = ctx.xd();
  bool stale = false;
  for (int k = 0; k < width_ && !stale; ++k)
    stale = !points_.agrees(static_cast<int>(m[k]), difference(ctx, k));
  return stale;
}

}  // namespace blocksim

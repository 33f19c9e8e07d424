#include "blocksim/blocks/multiport_switch.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "blocksim/blocks/switching.hpp"

namespace blocksim {

const ParamTable<MultiportSwitch::Params>& MultiportSwitch::param_table() {
  static const auto t =
      ParamTable<Params>()
          .integer("inputs", &Params::inputs, "", "number of data inputs", check::range(1, 64))
          .integer("width", &Params::width, "", "data signal width", check::width());
  return t;
}

MultiportSwitch::MultiportSwitch(const Params& p) : inputs_(p.inputs), width_(p.width) {
  add_input("control", 1);
  for (int i = 0; i < inputs_; ++i) add_input("u" + std::to_string(i + 1), width_);
  add_output("y", width_);
  add_discrete_states({1.0});
  add_zero_crossing("up");
  add_zero_crossing("down");
  for (int i = 0; i < inputs_; ++i)  // values [i w, (i + 1) w): d y / d u_(i+1)
    declare_diagonal(Of::output(0), Wrt::input(i + 1), width_);
  provide_partials();
}

double MultiportSwitch::port_for(double c, double current) const {
  const double n = inputs_;
  const bool keep_low = current > 1 ? c >= current - 0.5 : current == 1;
  const bool keep_high = current < n ? c <= current + 0.5 : current == n;
  if (current >= 1 && keep_low && keep_high) return current;
  return std::clamp(std::round(c), 1.0, n);
}

void MultiportSwitch::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(static_cast<int>(ctx.xd()[0]));
  std::copy(u, u + width_, y);
}

void MultiportSwitch::calc_partials(const Context& ctx, double* values) const {
  const int p = static_cast<int>(ctx.xd()[0]);
  for (int i = 1; i <= inputs_; ++i)
    for (int k = 0; k < width_; ++k) *values++ = i == p ? 1.0 : 0.0;
}

// An unwatched boundary (past the first or the last port) is a constant of its side.
void MultiportSwitch::calc_zero_crossings(const Context& ctx, double* g) const {
  const double c = ctx.in(0);
  const double p = ctx.xd()[0];
  g[0] = p < inputs_ ? switching::tie(c - (p + 0.5), -1.0) : -1.0;
  g[1] = p > 1 ? switching::tie(c - (p - 0.5), 1.0) : 1.0;
}

// At the start there is no port to keep (0).
void MultiportSwitch::update_modes(EventContext& ctx, bool keep) const {
  ctx.xd_mut()[0] = port_for(ctx.in(0), keep ? ctx.xd()[0] : 0.0);
}

bool MultiportSwitch::modes_stale(const Context& ctx) const {
  const double p = ctx.xd()[0];
  return port_for(ctx.in(0), p) != p;
}

}  // namespace blocksim

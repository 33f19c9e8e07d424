#include "jacobian_structure.hpp"

#include <algorithm>
#include <climits>
#include <vector>

namespace blocksim::sim {
namespace {

struct Hull {  // [lo, hi] of state indices; empty when lo > hi
  int lo = INT_MAX, hi = INT_MIN;
  void add(int a, int b) {
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  void add(const Hull& h) {
    if (h.lo <= h.hi) add(h.lo, h.hi);
  }
};

Hull own_states(const FlatBlock& fb) {
  Hull h;
  const int nx = fb.block->num_states();
  if (nx > 0) h.add(fb.slots.x_offset, fb.slots.x_offset + nx - 1);
  return h;
}

}  // namespace

JacobianBand jacobian_band(const Model& m) {
  const auto& sched = m.schedule();
  // Signal offset -> the hull of the output that starts there.
  std::vector<int> step_at(static_cast<std::size_t>(m.signal_size()) + 1, -1);
  std::vector<Hull> hull(sched.size());
  auto input_hull = [&](const FlatBlock& fb, int q, Hull& h) {
    if (!fb.slots.input_connected[q]) return;
    const int k = step_at[fb.slots.input_offsets[q]];
    if (k >= 0) h.add(hull[k]);
  };
  for (std::size_t k = 0; k < sched.size(); ++k) {  // drivers come first along feedthrough
    const FlatBlock& fb = m.blocks()[sched[k].block];
    Hull h = own_states(fb);
    for (int q : fb.block->outputs()[sched[k].port].feedthrough) input_hull(fb, q, h);
    hull[k] = h;
    step_at[fb.slots.output_offsets[sched[k].port]] = static_cast<int>(k);
  }
  JacobianBand band;
  for (int b : m.state_blocks()) {
    const FlatBlock& fb = m.blocks()[b];
    Hull h = own_states(fb);
    for (std::size_t q = 0; q < fb.block->inputs().size(); ++q)
      input_hull(fb, static_cast<int>(q), h);
    for (int i = fb.slots.x_offset; i < fb.slots.x_offset + fb.block->num_states(); ++i) {
      band.upper = std::max(band.upper, h.hi - i);
      band.lower = std::max(band.lower, i - h.lo);
    }
  }
  return band;
}

}  // namespace blocksim::sim

#include "zeno_guard.hpp"

#include <cmath>
#include <string>

#include "blocksim/errors.hpp"
#include "run_guards.hpp"

namespace blocksim::sim {

ZenoGuard::ZenoGuard(const Model& m, const SimOptions& o) : model_(m), opt_(o) {
  if (opt_.zeno_events > 0) seq_.resize(2 * static_cast<std::size_t>(m.num_zero_crossings()));
}

void ZenoGuard::check(double t, const std::vector<int>& fired) {
  if (seq_.empty()) return;
  for (int key : fired) {
    Sequence& s = seq_[static_cast<std::size_t>(key)];
    if (s.events > 0 && t == s.last_t) continue;  // again at the same instant (by a jump)
    if (s.events > 0) {
      const double gap = t - s.last_t;
      const double ratio = s.last_gap > 0 ? gap / s.last_gap : 0.0;
      // Shrinking, and by about the same ratio as before: a gap that collapses (a crossing
      // that fires again at once) is the onset of chattering, the chattering guard's.
      if (ratio > 0 && ratio <= opt_.zeno_max_ratio &&
          (s.ratios == 0 || ratio >= 0.5 * s.last_ratio)) {
        if (s.ratios++ == 0) s.first_gap = s.last_gap;
      } else {
        s.ratios = 0;
      }
      s.last_gap = gap;
      s.last_ratio = ratio;
    }
    s.last_t = t;
    ++s.events;
    if (s.ratios + 2 >= opt_.zeno_events && s.last_gap <= opt_.zeno_shrink * s.first_gap)
      raise(t, key, s);
  }
}

void ZenoGuard::raise(double t, int key, const Sequence& s) const {
  const double r = std::pow(s.last_gap / s.first_gap, 1.0 / s.ratios);
  const double t_star = t + s.last_gap * r / (1 - r);
  const int crossing = key / 2;
  std::string who = "a block";
  for (const FlatBlock& fb : model_.blocks()) {
    const int n = static_cast<int>(fb.block->zero_crossings().size());
    if (crossing >= fb.zc_offset && crossing < fb.zc_offset + n)
      who = describe_block(fb.path, fb.type) + ": zero crossing \"" +
            fb.block->zero_crossings()[crossing - fb.zc_offset].name + "\" (" +
            (key % 2 ? "rising" : "falling") + ")";
  }
  throw SolverError(
      "accumulating events (Zeno behaviour): " + who + ": " + std::to_string(s.ratios + 2) +
          " events whose gaps shrink by a ratio of " + fmt_num(r, 4) + " (from " +
          fmt_num(s.first_gap, 4) + " s to " + fmt_num(s.last_gap, 4) +
          " s) accumulate at t = " + fmt_num(t_star, 10) +
          " (predicted); the model has no solution past it; stopped at t = " + fmt_time(t),
      "model what happens at the accumulation, e.g. a ball that comes to rest: a mode in which "
      "it rests once the impact is slow (docs/events.md); the guard's settings are zeno_events "
      "(0: off), zeno_max_ratio, zeno_shrink",
      t);
}

}  // namespace blocksim::sim

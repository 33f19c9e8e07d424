// The Zeno guard (internal to the simulator): events of one zero crossing that accumulate at a
// finite time, after which the model has no solution (a bouncing ball without a resting mode:
// its bounces come ever closer and the solver, once they are below its resolution, steps over
// one and the ball falls through the floor).
//
// Per zero crossing and direction, the gaps between its successive events g_k = t_k - t_(k-1)
// and their ratios r_k = g_k / g_(k-1). A sequence of consecutive ratios in (0, zeno_max_ratio]
// (events that come closer; periodic ones have r = 1), each at least half the one before (a gap
// that collapses at once is the onset of chattering, which the chattering guard reports), of
// geometric mean r from its first gap
// g_f to the last g_n, r = (g_n / g_f)^(1 / ratios), accumulates at
//     t* = t_n + g_n r / (1 - r)     (the rest of the geometric series g_n (r + r^2 + ...)).
// The run stops with a SolverError naming the block, the crossing and t* once the sequence has
// at least zeno_events events and g_n <= zeno_shrink g_f, so early enough that the states are
// still resolved (a ball's bounce height goes as g_n^2: 10^-6 of the first at the default
// 10^-3), late enough that a model that leaves the sequence by a mode of its own (a ball that
// comes to rest when the impact is slow) does so first. A chirp's crossings, whose gaps shrink
// ever more slowly, never shrink that much with ratios below zeno_max_ratio. Only zero
// crossings count: time events and sample hits are scheduled by their blocks.
#pragma once

#include <vector>

#include "blocksim/model.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim::sim {

class ZenoGuard {
 public:
  ZenoGuard(const Model& m, const SimOptions& o);
  // After an event instant t: `fired` as EventInstant::crossings_fired(). Throws SolverError.
  void check(double t, const std::vector<int>& fired);

 private:
  struct Sequence {
    double last_t = 0.0;
    double last_gap = 0.0;   // 0: fewer than two events yet
    double first_gap = 0.0;  // of the current shrinking sequence
    double last_ratio = 0.0;
    int events = 0;  // events of this crossing so far
    int ratios = 0;  // consecutive shrinking ratios ending at the last event
  };
  [[noreturn]] void raise(double t, int key, const Sequence& s) const;

  const Model& model_;
  const SimOptions& opt_;
  std::vector<Sequence> seq_;  // 2 * crossing + rising
};

}  // namespace blocksim::sim

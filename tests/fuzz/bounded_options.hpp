// The fuzz target's small simulation budget, shared with the regression test that replays its
// findings (tests/core/fuzz_regressions_test.cpp).
#pragma once

#include <algorithm>

#include "blocksim/simulator.hpp"

// A small, bounded version of the diagram's own settings: at most 1 s of model time, 2000
// solver steps, about 200 output rows and `wall_seconds` of wall time. Invalid settings stay
// invalid (the simulator must reject them with a ParamError), so only sane values are shrunk.
inline blocksim::SimOptions bounded(blocksim::SimOptions o, double wall_seconds) {
  if (o.t_end > o.t_start + 1.0) o.t_end = o.t_start + 1.0;
  o.max_steps = std::min(o.max_steps, 2000L);
  const double span = o.t_end - o.t_start;
  if (o.output_step > 0 && span > 0 && span / o.output_step > 200) o.output_step = span / 200;
  if (o.output_times.size() > 200) o.output_times.resize(200);
  o.max_samples = std::min(o.max_samples, 5000L);
  o.max_consecutive_events = std::min(o.max_consecutive_events, 100);
  o.timeout = wall_seconds;
  o.progress = nullptr;
  o.interrupt = nullptr;
  return o;
}

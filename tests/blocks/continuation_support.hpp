// Helpers shared by the block tests: output grids off event instants, and snapshot
// continuations (see tests/core/snapshot_test.cpp): a diagram run whole and in two parts joined
// by Result::final_state at t1, compared.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"

namespace continuation_test {

// The same absolute output times for every run (a grid counted from another start would
// round differently).
inline std::vector<double> grid(double t0, double t1, double dt) {
  std::vector<double> t;
  for (long k = 0; t0 + k * dt <= t1 + 1e-12; ++k) t.push_back(t0 + k * dt);
  return t;
}

// Tight tolerances (rtol 1e-10, atol 1e-12), output every `dt` from 0.0013 on: off the event
// instants of tests whose events fall on round times (an output time a few ulps after an event
// time makes CVODE fail with CV_TOO_CLOSE, see tests/blocks/time_table_test.cpp).
inline blocksim::SimOptions tight_off_events(double t_end, double dt = 0.01) {
  blocksim::SimOptions o;
  o.t_end = t_end;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.output_times = grid(0.0013, t_end, dt);
  return o;
}

struct Split {
  blocksim::Result whole, second;
};

// d with o whole, and again from t1 on, continuing the first part's final state.
inline Split split_at(const blocksim::Diagram& d, const blocksim::SimOptions& o, double t1) {
  Split s{blocksim::simulate(d, o), {}};
  blocksim::SimOptions a = o;
  a.t_end = t1;
  blocksim::SimOptions b = o;
  b.t_start = t1;
  b.initial_state = blocksim::simulate(d, a).final_state;
  s.second = blocksim::simulate(d, b);
  return s;
}

// Largest |difference| of element k of `name` between the continuation and the whole run over
// the continuation's rows; infinity when the continuation logged nothing.
inline double gap(const Split& s, const std::string& name, int k = 0) {
  const auto a = s.whole.column(name, k), b = s.second.column(name, k);
  if (b.empty() || b.size() > a.size()) return INFINITY;
  const std::size_t offset = a.size() - b.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i)
    worst = std::max(worst, std::fabs(a[offset + i] - b[i]));
  return worst;
}

}  // namespace continuation_test

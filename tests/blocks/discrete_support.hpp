// Helpers shared by the discrete-block tests: hit times and sampling at hits and between them.
#pragma once

#include <vector>

#include "blocksim/sim_options.hpp"

namespace discrete_test {

inline double hit(double offset, double period, int k) {
  return offset + static_cast<double>(k) * period;
}

// Output at every hit k = 0..n-1 and 0.4 periods after it (rows 2k and 2k + 1).
inline blocksim::SimOptions at_hits(double offset, double period, int n) {
  blocksim::SimOptions o;
  o.t_start = 0.0;
  o.t_end = hit(offset, period, n - 1) + 0.5 * period;
  for (int k = 0; k < n; ++k) {
    o.output_times.push_back(hit(offset, period, k));
    o.output_times.push_back(hit(offset, period, k) + 0.4 * period);
  }
  return o;
}

}  // namespace discrete_test

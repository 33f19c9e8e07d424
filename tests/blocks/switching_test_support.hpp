// Helpers of the switching blocks' tests (Switch, Relay, RateLimiter, ...): the events of one
// block, and a snapshot continuation compared with the whole run (tight settings:
// tight_options, test_support.hpp).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

namespace switching_test {

inline const double kPi = std::acos(-1.0);

// `params` with the entries of `extra` set over them.
inline blocksim::Json merged(blocksim::Json params, const blocksim::Json& extra) {
  for (const auto& [k, v] : extra.items()) params[k] = v;
  return params;
}

// Feeds a.y + b.y (a Sum named "u") into input `to` ("block.port").
inline void feed_sum(blocksim::Diagram& d, const std::string& a, const std::string& b,
                     const std::string& to) {
  d.add("Sum", "u", {{"signs", "++"}});
  d.connect(a + ".y", "u.u1");
  d.connect(b + ".y", "u.u2");
  d.connect("u.y", to);
}

// For sampled blocks (hits every ts from 0): output at the n times halfway between the hits,
// where y is y[k] without an ambiguity at t_k, over [0, n ts].
inline blocksim::SimOptions between_hits(int n, double ts) {
  blocksim::SimOptions o = tight_options(ts * n, 0);
  for (int k = 0; k < n; ++k) o.output_times.push_back(ts * (k + 0.5));
  return o;
}

inline std::vector<blocksim::EventRecord> events_of(const blocksim::Result& r,
                                                    const std::string& block) {
  std::vector<blocksim::EventRecord> out;
  for (const auto& e : r.events)
    if (e.block == block) out.push_back(e);
  return out;
}

// Runs d over [0, t_end] whole and in two parts joined by a snapshot at t1 (output every dt
// from 0 in both), and returns the largest difference of `signal` over the second part. The two
// runs take different steps after t1 (the continuation restarts the solver there), so integrals
// agree to the solver's global error (~1e-8 at these tolerances), held modes exactly.
inline double continuation_error(const blocksim::Diagram& d, double t1, double t_end, double dt,
                                 const std::string& signal) {
  const blocksim::Model m(d);
  std::vector<double> grid;
  for (long k = 0; k * dt <= t_end + 1e-12; ++k)  // t1 itself where k dt rounds near it
    grid.push_back(std::fabs(k * dt - t1) < 1e-9 ? t1 : k * dt);
  blocksim::SimOptions o = tight_options(t_end, 0);
  o.output_times = grid;
  const blocksim::Result whole = blocksim::simulate(m, o);
  blocksim::SimOptions a = o;
  a.t_end = t1;
  const blocksim::Result first = blocksim::simulate(m, a);
  blocksim::SimOptions b = o;
  b.t_start = t1;
  b.initial_state = first.final_state;
  const blocksim::Result second = blocksim::simulate(m, b);
  const auto w = whole.column(signal), s = second.column(signal);
  EXPECT_GT(s.size(), 1u);
  const std::size_t offset = w.size() - s.size();
  EXPECT_EQ(whole.t[offset], second.t[0]);
  double worst = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    worst = std::max(worst, std::fabs(s[i] - w[offset + i]));
  return worst;
}

}  // namespace switching_test

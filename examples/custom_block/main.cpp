// A program linked against the installed blocksim: registers the custom block, simulates a step
// through it, and checks the result against the closed form. Exit code 0 when it matches.
#include <cmath>
#include <cstdio>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "rate_limited_lag.hpp"

// Step of height A at t0 into x' = sat((A - x)/tau, +-rate): x = rate (t - t0) until the lag
// takes over at x1 = A - rate tau (t1 = t0 + x1 / rate), then x = A - rate tau e^{-(t - t1)/tau}.
double closed_form(double t, double A, double t0, double tau, double rate) {
  if (t <= t0) return 0.0;
  const double x1 = A - rate * tau, t1 = t0 + x1 / rate;
  return t <= t1 ? rate * (t - t0) : A - rate * tau * std::exp(-(t - t1) / tau);
}

int main() {
  // [tutorial-program]
  blocksim::Registry registry;
  registry.add<RateLimitedLag>();
  blocksim::Diagram d;
  d.add("Step", "cmd", {{"time", 0.5}, {"final", 2.0}});
  d.add("RateLimitedLag", "act", {{"tau", 0.2}, {"rate", 4.0}}, registry);
  d.connect("cmd.y", "act.u");
  blocksim::SimOptions opt;
  opt.t_end = 2.0;
  opt.output_step = 1e-3;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const blocksim::Result r = blocksim::simulate(d, opt);
  // [tutorial-program]
  double worst = 0;
  const auto y = r.column("act.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    worst = std::fmax(worst, std::fabs(y[i] - closed_form(r.t[i], 2.0, 0.5, 0.2, 4.0)));
  std::printf("RateLimitedLag step response: max |error| vs closed form = %.3g over %zu samples\n",
              worst, r.t.size());
  return worst < 1e-6 ? 0 : 1;
}

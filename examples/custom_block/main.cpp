// A program linked against the installed blocksim: registers the custom blocks, simulates each
// in a diagram with a closed-form answer, and checks it. Exit code 0 when both match.
#include <cmath>
#include <cstdio>
#include <string>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "rate_limited_lag.hpp"
#include "stick_slip_mass.hpp"

// Step of height A at t0 into x' = sat((A - x)/tau, +-rate): x = rate (t - t0) until the lag
// takes over at x1 = A - rate tau (t1 = t0 + x1 / rate), then x = A - rate tau e^{-(t - t1)/tau}.
double lag_closed_form(double t, double A, double t0, double tau, double rate) {
  if (t <= t0) return 0.0;
  const double x1 = A - rate * tau, t1 = t0 + x1 / rate;
  return t <= t1 ? rate * (t - t0) : A - rate * tau * std::exp(-(t - t1) / tau);
}

// [tutorial-options]
// Tight tolerances and a sample every millisecond: the runs are compared with closed forms.
blocksim::SimOptions accurate_options(double t_end) {
  blocksim::SimOptions opt;
  opt.t_end = t_end;
  opt.output_step = 1e-3;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  return opt;
}
// [tutorial-options]

bool check_rate_limited_lag() {
  // [tutorial-program]
  blocksim::Registry registry;
  registry.add<RateLimitedLag>();
  blocksim::Diagram d;
  d.add("Step", "cmd", {{"time", 0.5}, {"final", 2.0}});
  d.add("RateLimitedLag", "act", {{"tau", 0.2}, {"rate", 4.0}}, registry);
  d.connect("cmd.y", "act.u");
  const blocksim::Result r = blocksim::simulate(d, accurate_options(2.0));
  // [tutorial-program]
  double worst = 0;
  const auto y = r.column("act.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    worst = std::fmax(worst, std::fabs(y[i] - lag_closed_form(r.t[i], 2.0, 0.5, 0.2, 4.0)));
  std::printf("RateLimitedLag step response: max |error| vs closed form = %.3g over %zu samples\n",
              worst, r.t.size());
  return worst < 1e-6;
}

// A mass sliding at v0 = 1 (mass 1, kinetic 1, breakaway 1.5) pushed by F = k t, k = 0.25:
// v = v0 + (k t^2 / 2 - kinetic t) / mass reaches 0 at t_stop = (kinetic - sqrt(kinetic^2 -
// 2 k mass v0)) / k = 4 - 2 sqrt(2), where |F| = k t_stop <= breakaway: it sticks until F =
// breakaway at t_break = breakaway / k = 6, then slides: v = (k (t^2 - t_break^2) / 2 - kinetic
// (t - t_break)) / mass.
struct StickSlipCase {
  double mass = 1, kinetic = 1, breakaway = 1.5, v0 = 1, k = 0.25;
  double t_stop() const { return (kinetic - std::sqrt(kinetic * kinetic - 2 * k * mass * v0)) / k; }
  double t_break() const { return breakaway / k; }
  double v(double t) const {
    if (t <= t_stop()) return v0 + (k * t * t / 2 - kinetic * t) / mass;
    if (t <= t_break()) return 0.0;
    const double tb = t_break();
    return (k * (t * t - tb * tb) / 2 - kinetic * (t - tb)) / mass;
  }
};

// The time of the first event of `block` whose record contains `what` (NaN if none).
double event_time(const blocksim::Result& r, const std::string& block, const std::string& what) {
  for (const auto& e : r.events)
    if (e.block == block && e.what.find(what) != std::string::npos) return e.t;
  return std::nan("");
}

bool check_stick_slip_mass() {
  const StickSlipCase c;
  blocksim::Registry registry;
  registry.add<StickSlipMass>();
  blocksim::Diagram d;
  d.add("Ramp", "force", {{"slope", c.k}});
  d.add("StickSlipMass", "mass",
        {{"mass", c.mass}, {"kinetic", c.kinetic}, {"breakaway", c.breakaway}, {"v0", c.v0}},
        registry);
  d.connect("force.y", "mass.F");
  const blocksim::Result r = blocksim::simulate(d, accurate_options(8.0));
  const double stop_err = std::fabs(event_time(r, "mass", "\"stop\"") - c.t_stop());
  const double break_err = std::fabs(event_time(r, "mass", "\"break_fwd\"") - c.t_break());
  double worst = 0;
  const auto v = r.column("mass.v");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    worst = std::fmax(worst, std::fabs(v[i] - c.v(r.t[i])));
  std::printf(
      "StickSlipMass under a ramp: sticks at t = %.10f (|error| %.2g), breaks away at t = %.10f "
      "(|error| %.2g), %zu events; max |v error| = %.3g\n",
      c.t_stop(), stop_err, c.t_break(), break_err, r.events.size(), worst);
  return stop_err < 1e-8 && break_err < 1e-8 && worst < 1e-6;  // NaN (no event) fails
}

int main() {
  const bool lag_ok = check_rate_limited_lag();
  const bool mass_ok = check_stick_slip_mass();
  return lag_ok && mass_ok ? 0 : 1;
}

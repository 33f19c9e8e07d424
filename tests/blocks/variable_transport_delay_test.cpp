// VariableTransportDelay: a constant delay against TransportDelay and sin(t - d); a ramp delay
// against the closed form sin(t - d(t)), clamped at max_delay; a delayed step released by the
// zero crossing at t - d(t) = t_step, located to 1e-8; a snapshot continuation; the
// linearisation refused (-1); parameter errors.
#include "blocksim/blocks/variable_transport_delay.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "continuation_support.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {
// u -> VTD with the delay from block "d" (added by the caller). u = sin(t) comes from a
// harmonic oscillator (two integrators), so that the solver's steps, and with them the
// recorded history, resolve it (a Sine block alone has no state to control the step); or u is
// a unit step at t = 1.
Diagram with_delay(Diagram d, const Json& params, bool step = false) {
  if (step) {
    d.add("Step", "u", {{"time", 1.0}});
  } else {
    d.add("Integrator", "u", {{"x0", {0.0}}});
    d.add("Integrator", "cos", {{"x0", {1.0}}});
    d.add("Gain", "minus", {{"k", -1.0}});
    d.connect("cos.y", "u.u");
    d.connect("u.y", "minus.u");
    d.connect("minus.y", "cos.u");
  }
  d.add("VariableTransportDelay", "vtd", params);
  d.connect("u.y", "vtd.u");
  d.connect("d.y", "vtd.d");
  return d;
}

// d(t) = 0.2 + 0.1 t.
Diagram ramp_delay() {
  Diagram d;
  d.add("Ramp", "d", {{"slope", 0.1}, {"initial_output", 0.2}});
  return d;
}
}  // namespace

TEST(VariableTransportDelay, ConstantDelayMatchesTransportDelay) {
  Diagram d;
  d.add("Constant", "d", {{"value", {0.7}}});
  d = with_delay(d, {{"max_delay", 2.0}});
  d.add("TransportDelay", "td", {{"delay", 0.7}});
  d.connect("u.y", "td.u");
  const Result r = simulate(d, continuation_test::tight_off_events(8.0));
  const auto y = r.column("vtd.y"), ref = r.column("td.y");
  double worst = 0.0, worst_td = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double exact = r.t[i] < 0.7 ? 0.0 : std::sin(r.t[i] - 0.7);
    worst = std::max(worst, std::fabs(y[i] - exact));
    worst_td = std::max(worst_td, std::fabs(y[i] - ref[i]));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_td, 1e-6);
}

TEST(VariableTransportDelay, RampDelayAgainstTheClosedFormAndClamped) {
  // y = sin(t - 0.2 - 0.1 t) from t - d(t) = 0 (t = 2/9) on; d clamps at 0.5 from t = 3.
  const Result r = simulate(with_delay(ramp_delay(), {{"max_delay", 0.5}}),
                            continuation_test::tight_off_events(8.0));
  const auto y = r.column("vtd.y");
  double worst = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i], dt = std::min(0.2 + 0.1 * t, 0.5);
    const double exact = t - dt < 0 ? 0.0 : std::sin(t - dt);
    worst = std::max(worst, std::fabs(y[i] - exact));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(VariableTransportDelay, DelayedStepIsReleasedAtTheCrossing) {
  // u steps to 1 at t = 1: y steps when t - 0.2 - 0.1 t = 1, t = 4/3.
  const Result r = simulate(with_delay(ramp_delay(), {{"max_delay", 1.0}}, true),
                            continuation_test::tight_off_events(3.0));
  int releases = 0;
  for (const auto& e : r.events) {
    if (e.block != "vtd") continue;
    ++releases;
    if (releases == 2) {
      EXPECT_NEAR(e.t, 4.0 / 3.0, 1e-8) << e.what;
    }
  }
  EXPECT_EQ(releases, 2);  // the start (t = 2/9) and the step
  const auto y = r.column("vtd.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], r.t[i] < 4.0 / 3.0 ? 0.0 : 1.0, 1e-12) << "t = " << r.t[i];
}

TEST(VariableTransportDelay, SnapshotContinuationMatchesTheWholeRun) {
  Diagram d = with_delay(ramp_delay(), {{"max_delay", 0.6}});
  d.add("Integrator", "i");
  d.connect("vtd.y", "i.u");
  SimOptions o = continuation_test::tight_off_events(6.0);
  const auto s = continuation_test::split_at(d, o, 2.5);
  // The restart changes the solver's steps, so the history recorded after t1 differs at the
  // level of its interpolation error (measured 1.5e-7); a history lost at t1 would give O(1).
  EXPECT_LT(continuation_test::gap(s, "vtd.y"), 1e-6);
  EXPECT_LT(continuation_test::gap(s, "i.y"), 1e-6);
}

TEST(VariableTransportDelay, LinearisationRefusedAndParameterErrors) {
  EXPECT_EQ(VariableTransportDelay(VariableTransportDelay::Params{}).linearization_delay(), -1.0);
  Diagram d;
  EXPECT_THROW_MSG(d.add("VariableTransportDelay", "v", {{"max_delay", 0.0}}), ParamError,
                   "block \"v\" (type VariableTransportDelay)", "parameter \"max_delay\"");
  EXPECT_THROW_MSG(d.add("VariableTransportDelay", "v", {{"interpolation", "spline"}}), ParamError,
                   "parameter \"interpolation\"");
}

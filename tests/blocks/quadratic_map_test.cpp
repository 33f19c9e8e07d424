// QuadraticMap: the paper's eq. (24) against its closed form, the clamp at lower = 0 (mode and
// zero crossings at the roots of eq. 24), the slope and rate outputs, and parameter errors.
#include "blocksim/blocks/quadratic_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

constexpr double kA = 1.374, kB = -5.138, kC = 2.778;
double p(double x) { return (kA * x + kB) * x + kC; }
double dp(double x) { return 2 * kA * x + kB; }
// Roots of eq. (24) by the quadratic formula.
const double kDisc = std::sqrt(kB * kB - 4 * kA * kC);
const double kRoot1 = (-kB - kDisc) / (2 * kA), kRoot2 = (-kB + kDisc) / (2 * kA);

// x = x0 + t (x_dot = 1) into a QuadraticMap with `params`.
Result ramp_through(const Json& params, double x0, double t_end, bool connect_rate = true) {
  Diagram d;
  d.add("Constant", "one");
  d.add("Integrator", "x", {{"x0", {x0}}});
  d.add("QuadraticMap", "map", params);
  d.connect("one.y", "x.u");
  d.connect("x.y", "map.x");
  if (connect_rate) d.connect("one.y", "map.x_dot");
  SimOptions o;
  o.t_end = t_end;
  o.output_step = 0.01;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return simulate(d, o);
}

}  // namespace

TEST(QuadraticMap, DefaultsAreEquation24) {
  const QuadraticMap::Params p;
  EXPECT_EQ(p.a, 1.374);
  EXPECT_EQ(p.b, -5.138);
  EXPECT_EQ(p.c, 2.778);
  EXPECT_EQ(p.lower, -kInfinity);
  const QuadraticMap m(p);
  EXPECT_EQ(m.num_discrete_states(), 0);  // no clamp: no mode, no zero crossing
  EXPECT_TRUE(m.zero_crossings().empty());
}

TEST(QuadraticMap, UnclampedMatchesClosedForm) {
  // x = t - 1 on [-1, 4]: y = p(x), slope = p'(x), rate = p'(x) * 1. Tolerance 1e-9 absolute
  // (x comes from an Integrator of a constant, exact to rounding).
  const Result r = ramp_through(Json::object(), -1.0, 5.0);
  const auto x = r.column("x.y"), y = r.column("map.y");
  const auto slope = r.column("map.slope"), rate = r.column("map.rate");
  ASSERT_EQ(r.t.size(), 501u);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(x[i], r.t[i] - 1.0, 1e-9);
    EXPECT_NEAR(y[i], p(x[i]), 1e-9) << "t = " << r.t[i];
    EXPECT_NEAR(slope[i], dp(x[i]), 1e-9);
    EXPECT_NEAR(rate[i], dp(x[i]), 1e-9);
  }
  EXPECT_TRUE(r.events.empty());
}

TEST(QuadraticMap, RateIsZeroWhenXDotIsUnconnected) {
  const Result r = ramp_through(Json::object(), 0.0, 1.0, false);
  for (double v : r.column("map.rate")) EXPECT_EQ(v, 0.0);
  EXPECT_NEAR(r.column("map.slope").back(), dp(1.0), 1e-9);
}

TEST(QuadraticMap, ClampAtZeroSwitchesAtTheRootsOfEquation24) {
  // x = t on [0, 4] passes both roots: clamped (y = 0, slope = rate = 0) on [root1, root2].
  const Result r = ramp_through({{"lower", 0.0}}, 0.0, 4.0);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, kRoot1, 1e-9);  // root finder to solver tolerance
  EXPECT_NEAR(r.events[1].t, kRoot2, 1e-9);
  EXPECT_EQ(r.events[0].what, "zero crossing \"lower\" (falling)");
  EXPECT_EQ(r.events[1].what, "zero crossing \"lower\" (rising)");
  const auto x = r.column("x.y"), y = r.column("map.y");
  const auto slope = r.column("map.slope"), rate = r.column("map.rate");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const bool clamped = x[i] > kRoot1 && x[i] < kRoot2;
    EXPECT_NEAR(y[i], std::max(p(x[i]), 0.0), 1e-9) << "t = " << r.t[i];
    EXPECT_GE(y[i], 0.0);
    EXPECT_NEAR(slope[i], clamped ? 0.0 : dp(x[i]), 1e-9) << "t = " << r.t[i];
    EXPECT_NEAR(rate[i], slope[i], 1e-15);
  }
}

TEST(QuadraticMap, StartsClampedWhenTheInputIsInsideTheClampedRange) {
  // x0 = 2 (p = -2.02): clamped from the start; released when x reaches root2 at t = root2 - 2.
  const Result r = ramp_through({{"lower", 0.0}}, 2.0, 2.0);
  EXPECT_EQ(r.column("map.y")[0], 0.0);
  EXPECT_EQ(r.column("map.slope")[0], 0.0);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, kRoot2 - 2.0, 1e-9);
  EXPECT_NEAR(r.column("map.y").back(), p(4.0), 1e-9);
}

// x jumps from 0 to 2 (into the clamped range) at the Step's time event: no root is seen by the
// solver, so the engine must fire the crossing that the jump made (else y = p(2) = -2.002).
TEST(QuadraticMap, InputJumpIntoTheClampedRangeAtAnEvent) {
  Diagram d;
  d.add("Step", "x", {{"time", 1.0}, {"final", 2.0}});
  d.add("QuadraticMap", "map", {{"lower", 0.0}});
  d.connect("x.y", "map.x");
  SimOptions o;
  o.t_end = 2.0;
  o.output_step = 0.5;
  const Result r = simulate(d, o);
  EXPECT_EQ(r.column("map.y").back(), 0.0);
}

TEST(QuadraticMap, CustomCoefficientsAndLowerBound) {
  // y = max(-x^2 + 4, 3) on x = t - 2, t in [0, 4]: clamped for |x| > 1.
  const Result r = ramp_through({{"a", -1.0}, {"b", 0.0}, {"c", 4.0}, {"lower", 3.0}}, -2.0, 4.0);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, 1.0, 1e-9);
  EXPECT_NEAR(r.events[1].t, 3.0, 1e-9);
  const auto x = r.column("x.y"), y = r.column("map.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], std::max(4.0 - x[i] * x[i], 3.0), 1e-9);
}

TEST(QuadraticMap, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("QuadraticMap", "m", {{"lower", "inf"}}), ParamError,
                   "block \"m\" (type QuadraticMap)", "parameter \"lower\": must be below +inf",
                   "use -inf (the default) for no clamp");
  EXPECT_THROW_MSG(d.add("QuadraticMap", "m", {{"a", "inf"}}), ParamError,
                   "parameter \"a\": expected a number");
  EXPECT_THROW_MSG(d.add("QuadraticMap", "m", {{"d", 1.0}}), ParamError,
                   "parameter \"d\": unknown parameter");
}

// MinMax: max(sin t, cos t) switching at pi/4 + k pi, min over the elements of one wide input, a
// jump past the selected input (the refresh), a snapshot continuation and parameter errors.
#include "blocksim/blocks/min_max.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// max(sin t, cos t) and its integral.
Diagram max_sin_cos() {
  Diagram d;
  d.add("Sine", "s");
  d.add("Sine", "c", {{"phase", kPi / 2}});
  d.add("MinMax", "mm", {{"function", "max"}, {"inputs", 2}});
  d.add("Integrator", "i");
  d.connect("s.y", "mm.u1");
  d.connect("c.y", "mm.u2");
  d.connect("mm.y", "i.u");
  return d;
}

}  // namespace

TEST(MinMax, MaxOfSineAndCosineSwitchesWhereTheyCross) {
  const Result r = simulate(max_sin_cos(), tight_options(2 * kPi, 0.01));
  const auto ev = events_of(r, "mm");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].t, kPi / 4, 1e-8);  // sin overtakes cos
  EXPECT_EQ(ev[0].what, "zero crossing \"u1\" (falling)");
  EXPECT_NEAR(ev[1].t, 5 * kPi / 4, 1e-8);  // cos overtakes sin
  EXPECT_EQ(ev[1].what, "zero crossing \"u2\" (falling)");
  const auto y = r.column("mm.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], std::max(std::sin(r.t[i]), std::cos(r.t[i])), 1e-8) << r.t[i];
  // int_0^{2 pi} max(sin, cos) = (1/2) int |sin - cos| = (1/2) sqrt(2) * 4.
  EXPECT_NEAR(r.column("i.y").back(), 2 * std::sqrt(2.0), 1e-8);
}

TEST(MinMax, MinOverTheElementsOfOneInput) {
  Diagram d;
  d.add("Sine", "s");
  d.add("Constant", "half", {{"value", {0.5}}});
  d.add("Mux", "mx", {{"widths", {1.0, 1.0}}});
  d.add("MinMax", "mm", {{"width", 2}});
  d.connect("s.y", "mx.u1");
  d.connect("half.y", "mx.u2");
  d.connect("mx.y", "mm.u");
  const Result r = simulate(d, tight_options(3.0, 0.01));
  const auto ev = events_of(r, "mm");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].t, kPi / 6, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"u[1]\" (falling)");  // 0.5 becomes the smaller
  EXPECT_NEAR(ev[1].t, 5 * kPi / 6, 1e-8);
  EXPECT_EQ(ev[1].what, "zero crossing \"u[0]\" (falling)");
  const auto y = r.column("mm.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], std::min(std::sin(r.t[i]), 0.5), 1e-8) << r.t[i];
}

TEST(MinMax, JumpPastTheSelectedInputSwitchesAtTheJump) {
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}, {"final", 2.0}});
  d.add("Constant", "one", {{"value", {1.0}}});
  d.add("MinMax", "mm", {{"function", "max"}, {"inputs", 2}});
  d.add("Integrator", "i");
  d.connect("s.y", "mm.u1");
  d.connect("one.y", "mm.u2");
  d.connect("mm.y", "i.u");
  const Result r = simulate(d, tight_options(2.0, 0.5));
  EXPECT_EQ(r.column("mm.y"), (std::vector<double>{1, 1, 2, 2, 2}));
  EXPECT_NEAR(r.column("i.y").back(), 3.0, 1e-10);
}

TEST(MinMax, SnapshotContinuationMatchesTheWholeRun) {
  EXPECT_LT(continuation_error(max_sin_cos(), 2.0, 7.0, 0.1, "i.y"), 1e-7);
}

TEST(MinMax, ParameterErrors) {
  const auto& t = MinMax::param_table();
  EXPECT_THROW_MSG(MinMax(t.parse({{"function", "mean"}})), ParamError, "function", "min", "max");
  EXPECT_THROW_MSG(MinMax(t.parse({{"inputs", 0}})), ParamError, "inputs");
  EXPECT_THROW_MSG(MinMax(t.parse({{"width", 0}})), ParamError, "width");
}

// MultiportSwitch: a sine control moving up and down through the ports (switching instants at
// the half-integer crossings, clamping at the first and last port), a jump of the control, the
// data passing through, a snapshot continuation and parameter errors.
#include "blocksim/blocks/multiport_switch.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// control = 2 + 1.5 sin t over the data 10, 20 + sin(3 t), 30; and the integral of y.
Diagram sine_control() {
  Diagram d;
  d.add("Sine", "c", {{"amplitude", 1.5}, {"bias", 2.0}});
  d.add("Constant", "ten", {{"value", {10.0}}});
  d.add("Sine", "mid", {{"frequency", 3.0}, {"bias", 20.0}});
  d.add("Constant", "thirty", {{"value", {30.0}}});
  d.add("MultiportSwitch", "ms", {{"inputs", 3}});
  d.add("Integrator", "i");
  d.connect("c.y", "ms.control");
  d.connect("ten.y", "ms.u1");
  d.connect("mid.y", "ms.u2");
  d.connect("thirty.y", "ms.u3");
  d.connect("ms.y", "i.u");
  return d;
}

}  // namespace

TEST(MultiportSwitch, SineControlSelectsThePortsInTurn) {
  const Result r = simulate(sine_control(), tight_options(2 * kPi, 0.01));
  // c = 2.5 at sin t = 1/3, c = 1.5 at sin t = -1/3; c stays within [0.5, 3.5], clamped.
  const double a = std::asin(1.0 / 3.0);
  const std::vector<std::pair<double, const char*>> expected = {
      {a, "zero crossing \"up\" (rising)"},             // 2 -> 3
      {kPi - a, "zero crossing \"down\" (falling)"},    // 3 -> 2
      {kPi + a, "zero crossing \"down\" (falling)"},    // 2 -> 1
      {2 * kPi - a, "zero crossing \"up\" (rising)"}};  // 1 -> 2
  const auto ev = events_of(r, "ms");
  ASSERT_EQ(ev.size(), expected.size());
  for (std::size_t k = 0; k < ev.size(); ++k) {
    EXPECT_NEAR(ev[k].t, expected[k].first, 1e-8) << k;
    EXPECT_EQ(ev[k].what, expected[k].second) << k;
  }
  const auto y = r.column("ms.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i], c = 2 + 1.5 * std::sin(t);
    if (std::fabs(c - 2.5) < 1e-7 || std::fabs(c - 1.5) < 1e-7) continue;
    const double expect = c > 2.5 ? 30.0 : (c < 1.5 ? 10.0 : 20 + std::sin(3 * t));
    EXPECT_NEAR(y[i], expect, 1e-12) << "t = " << t;
  }
  // int y = 30 (pi - 2a) + 10 (pi - 2a) + int of 20 + sin 3t over [0, a], [pi - a, pi + a],
  // [2 pi - a, 2 pi].
  auto mid = [](double t0, double t1) {
    return 20 * (t1 - t0) + (std::cos(3 * t0) - std::cos(3 * t1)) / 3;
  };
  const double expect =
      40 * (kPi - 2 * a) + mid(0, a) + mid(kPi - a, kPi + a) + mid(2 * kPi - a, 2 * kPi);
  EXPECT_NEAR(r.column("i.y").back(), expect, 1e-7);
}

TEST(MultiportSwitch, ControlJumpAndOutOfRangeControl) {
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}, {"initial", -4.0}, {"final", 2.6}});
  d.add("Constant", "a", {{"value", {1.0, 2.0}}});
  d.add("Constant", "b", {{"value", {3.0, 4.0}}});
  d.add("Constant", "c", {{"value", {5.0, 6.0}}});
  d.add("MultiportSwitch", "ms", {{"inputs", 3}, {"width", 2}});
  d.connect("s.y", "ms.control");
  d.connect("a.y", "ms.u1");
  d.connect("b.y", "ms.u2");
  d.connect("c.y", "ms.u3");
  const Result r = simulate(d, tight_options(2.0, 1.0));  // -4 selects u1; 2.6 rounds to 3
  EXPECT_EQ(r.get("ms.y").data, (std::vector<double>{1, 2, 5, 6, 5, 6}));
}

TEST(MultiportSwitch, SnapshotContinuationMatchesTheWholeRun) {
  EXPECT_LT(continuation_error(sine_control(), 2.0, 7.0, 0.1, "i.y"), 1e-7);
  EXPECT_LT(continuation_error(sine_control(), 3.5, 7.0, 0.1, "ms.y"), 1e-9);
}

TEST(MultiportSwitch, ParameterErrors) {
  const auto& t = MultiportSwitch::param_table();
  EXPECT_THROW_MSG(MultiportSwitch(t.parse({{"inputs", 0}})), ParamError, "inputs");
  EXPECT_THROW_MSG(MultiportSwitch(t.parse({{"width", 0}})), ParamError, "width");
}

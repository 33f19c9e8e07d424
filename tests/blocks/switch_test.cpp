// Switch: switching instants of a sine control against asin times, the criteria at a tie, the
// refresh after a jump of the control, vectors, a snapshot continuation and parameter errors.
#include "blocksim/blocks/switch.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// y = switch(u1 = sin(3 t), u2 = sin t, u3 = -2) with `params`, and its integral.
Diagram sine_switch(const Json& params) {
  Diagram d;
  d.add("Sine", "data", {{"frequency", 3.0}});
  d.add("Sine", "control");
  d.add("Constant", "low", {{"value", {-2.0}}});
  d.add("Switch", "sw", params);
  d.add("Integrator", "i");
  d.connect("data.y", "sw.u1");
  d.connect("control.y", "sw.u2");
  d.connect("low.y", "sw.u3");
  d.connect("sw.y", "i.u");
  return d;
}

}  // namespace

TEST(Switch, SwitchesAtTheThresholdCrossingsOfASine) {
  const Result r = simulate(sine_switch({{"threshold", 0.5}}), tight_options(2 * kPi, 0.01));
  // sin t = 0.5 at a = pi / 6 (rising) and pi - a (falling).
  const double a = kPi / 6;
  const auto ev = events_of(r, "sw");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].t, a, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"above\" (rising)");
  EXPECT_NEAR(ev[1].t, kPi - a, 1e-8);
  EXPECT_EQ(ev[1].what, "zero crossing \"below\" (falling)");
  const auto y = r.column("sw.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_EQ(y[i], std::sin(t) >= 0.5 ? std::sin(3 * t) : -2.0) << "t = " << t;
  }
  // int sin(3t) over [a, pi - a] = (cos 3a - cos(3 pi - 3a)) / 3 = 0 (3a = pi / 2), and -2 over
  // the rest of [0, 2 pi] (length 2 pi - (pi - 2a)).
  EXPECT_NEAR(r.column("i.y").back(), -2.0 * (kPi + 2 * a), 1e-8);
}

TEST(Switch, CriteriaAtATieAndNonZero) {
  Diagram d;
  d.add("Constant", "one", {{"value", {1.0}}});
  d.add("Constant", "two", {{"value", {2.0}}});
  d.add("Constant", "half", {{"value", {0.5}}});
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("Switch", "ge", {{"threshold", 0.5}});
  d.add("Switch", "gt", {{"criterion", "u2>threshold"}, {"threshold", 0.5}});
  d.add("Switch", "nz0", {{"criterion", "u2~=0"}, {"threshold", 7.0}});  // threshold unused
  d.add("Switch", "nz1", {{"criterion", "u2~=0"}});
  for (const char* b : {"ge", "gt", "nz0", "nz1"}) {
    d.connect("one.y", std::string(b) + ".u1");
    d.connect("two.y", std::string(b) + ".u3");
  }
  d.connect("half.y", "ge.u2");
  d.connect("half.y", "gt.u2");
  d.connect("zero.y", "nz0.u2");
  d.connect("half.y", "nz1.u2");
  const Result r = simulate(d, tight_options(1.0, 0.5));
  EXPECT_EQ(r.column("ge.y"), (std::vector<double>{1, 1, 1}));  // 0.5 >= 0.5
  EXPECT_EQ(r.column("gt.y"), (std::vector<double>{2, 2, 2}));  // not 0.5 > 0.5
  EXPECT_EQ(r.column("nz0.y"), (std::vector<double>{2, 2, 2}));
  EXPECT_EQ(r.column("nz1.y"), (std::vector<double>{1, 1, 1}));
  EXPECT_TRUE(r.events.empty());
}

TEST(Switch, ControlSteppingOntoAndLeavingTheThreshold) {
  // u2 = Ramp from 1 with slope -1 reaches 0 at t = 1 and goes on below; "u2>threshold" with
  // threshold 0 gives u1 before 1, u3 from 1 on. u2~=0 on a Step 0 -> 1 at t = 0.5 switches at
  // the step (the refresh), and the integral of u1 = 1 counts only after it.
  Diagram d;
  d.add("Ramp", "ramp", {{"slope", -1.0}, {"initial_output", 1.0}});
  d.add("Step", "step", {{"time", 0.5}});
  d.add("Constant", "one", {{"value", {1.0}}});
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("Switch", "gt", {{"criterion", "u2>threshold"}});
  d.add("Switch", "nz", {{"criterion", "u2~=0"}});
  d.add("Integrator", "i");
  d.connect("one.y", "gt.u1");
  d.connect("zero.y", "gt.u3");
  d.connect("ramp.y", "gt.u2");
  d.connect("one.y", "nz.u1");
  d.connect("zero.y", "nz.u3");
  d.connect("step.y", "nz.u2");
  d.connect("nz.y", "i.u");
  const Result r = simulate(d, tight_options(2.0, 0.25));
  // u2 may be exactly 0 at t = 1 (a ramp is exact; 1 is an output time): then mode 0 (the tie,
  // set by a refresh or a crossing) comes first and mode -1 a moment later, with the same output.
  const auto ev = events_of(r, "gt");
  ASSERT_GE(ev.size(), 1u);
  ASSERT_LE(ev.size(), 2u);
  for (const auto& e : ev) EXPECT_NEAR(e.t, 1.0, 1e-8);
  EXPECT_EQ(r.column("gt.y"), (std::vector<double>{1, 1, 1, 1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(r.column("nz.y"), (std::vector<double>{0, 0, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_NEAR(r.column("i.y").back(), 1.5, 1e-10);
}

TEST(Switch, VectorElementsSwitchSeparately) {
  Diagram d;
  d.add("Sine", "s");
  d.add("Constant", "th", {{"value", {-0.2, 0.5}}});
  d.add("Mux", "mx", {{"widths", {1.0, 1.0}}});
  d.add("Sum", "u2", {{"signs", "+-"}, {"width", 2}});
  d.add("Constant", "a", {{"value", {1.0, 2.0}}});
  d.add("Constant", "b", {{"value", {-1.0, -2.0}}});
  d.add("Switch", "sw", {{"width", 2}});
  d.connect("s.y", "mx.u1");
  d.connect("s.y", "mx.u2");
  d.connect("mx.y", "u2.u1");
  d.connect("th.y", "u2.u2");  // u2 = (sin t + 0.2, sin t - 0.5)
  d.connect("a.y", "sw.u1");
  d.connect("u2.y", "sw.u2");
  d.connect("b.y", "sw.u3");
  const Result r = simulate(d, tight_options(4.0, 0.0));
  const auto ev = events_of(r, "sw");
  ASSERT_EQ(ev.size(), 3u);  // [1] above at pi/6, [1] below at 5 pi / 6, [0] below later
  EXPECT_NEAR(ev[0].t, kPi / 6, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"above[1]\" (rising)");
  EXPECT_NEAR(ev[1].t, 5 * kPi / 6, 1e-8);
  EXPECT_EQ(ev[1].what, "zero crossing \"below[1]\" (falling)");
  EXPECT_NEAR(ev[2].t, kPi + std::asin(0.2), 1e-8);
  EXPECT_EQ(ev[2].what, "zero crossing \"below[0]\" (falling)");
  const Series& y = r.get("sw.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double s = std::sin(r.t[i]);
    if (std::fabs(s + 0.2) < 1e-9 || std::fabs(s - 0.5) < 1e-9) continue;  // the event rows
    EXPECT_EQ(y.data[2 * i], s >= -0.2 ? 1.0 : -1.0) << r.t[i];
    EXPECT_EQ(y.data[2 * i + 1], s >= 0.5 ? 2.0 : -2.0) << r.t[i];
  }
}

TEST(Switch, SnapshotContinuationMatchesTheWholeRun) {
  // t1 = 1 between the switches (pi/6, 5 pi/6: the mode is carried), t1 = 2.8 after both.
  const Diagram d = sine_switch({{"threshold", 0.5}});
  EXPECT_LT(continuation_error(d, 1.0, 6.0, 0.1, "i.y"), 1e-7);
  EXPECT_LT(continuation_error(d, 2.8, 6.0, 0.1, "sw.y"), 1e-7);
}

TEST(Switch, ParameterErrors) {
  EXPECT_THROW_MSG(Switch(Switch::param_table().parse({{"criterion", "u2<threshold"}})), ParamError,
                   "criterion", "u2>=threshold", "u2>threshold", "u2~=0");
  EXPECT_THROW_MSG(Switch(Switch::param_table().parse({{"width", 0}})), ParamError, "width");
  EXPECT_THROW_MSG(Switch(Switch::param_table().parse({{"threshold", "inf"}})), ParamError,
                   "threshold");
}

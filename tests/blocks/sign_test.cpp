// Sign: the square wave sign(sin t) with switches at k pi, sign(0) = 0, a start at 0, the
// integral of the square wave, vector inputs, jumps, and parameter errors.
#include "blocksim/blocks/sign.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const double kPi = std::acos(-1.0);

double sign(double u) { return u > 0 ? 1.0 : (u < 0 ? -1.0 : 0.0); }

}  // namespace

TEST(Sign, SquareWaveSwitchesAtZeroCrossings) {
  Diagram d;
  d.add("Sine", "u", {{"phase", 0.5}});
  d.add("Sign", "s");
  d.add("Integrator", "i");
  d.connect("u.y", "s.u");
  d.connect("s.y", "i.u");
  const Result r = simulate(d, tight_options(7.0, 0.01));
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, kPi - 0.5, 1e-8);
  EXPECT_EQ(r.events[0].what, "zero crossing \"negative\" (falling)");
  EXPECT_NEAR(r.events[1].t, 2 * kPi - 0.5, 1e-8);
  EXPECT_EQ(r.events[1].what, "zero crossing \"positive\" (rising)");
  const auto y = r.column("s.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_EQ(y[i], sign(std::sin(r.t[i] + 0.5))) << "t = " << r.t[i];
  // int_0^7 sign(sin(t + 0.5)) dt = (pi - 0.5) - pi + (7 - (2 pi - 0.5)).
  EXPECT_NEAR(r.column("i.y").back(), 7.0 - 2 * kPi, 1e-8);
}

TEST(Sign, ZeroInputGivesZeroAndLeavingZeroIsSeen) {
  Diagram d;
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("Sine", "down", {{"amplitude", -1.0}});
  d.add("Sign", "s0");
  d.add("Sign", "s1");
  d.connect("zero.y", "s0.u");
  d.connect("down.y", "s1.u");
  const Result r = simulate(d, tight_options(3.0, 0.25));
  for (double y : r.column("s0.y")) EXPECT_EQ(y, 0.0);
  const auto y1 = r.column("s1.y");
  EXPECT_EQ(y1[0], 0.0);  // -sin 0 = 0
  for (std::size_t i = 1; i < r.t.size(); ++i) EXPECT_EQ(y1[i], -1.0) << "t = " << r.t[i];
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_LT(r.events[0].t, 1e-9);
  EXPECT_EQ(r.events[0].what, "zero crossing \"negative\" (falling)");
}

TEST(Sign, ElementsAndJumps) {
  // Element 0 jumps 2 -> -3 at a Step (a refresh at the step), element 1 is sin t.
  Diagram d;
  d.add("Step", "st", {{"time", 1.0}, {"initial", 2.0}, {"final", -3.0}});
  d.add("Sine", "u");
  d.add("Mux", "m");
  d.add("Sign", "s", {{"width", 2}});
  d.connect("st.y", "m.u1");
  d.connect("u.y", "m.u2");
  d.connect("m.y", "s.u");
  const Result r = simulate(d, tight_options(4.0, 0.5));
  const auto& y = r.get("s.y").data;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_EQ(y[2 * i], r.t[i] < 1.0 ? 1.0 : -1.0) << "t = " << r.t[i];
    EXPECT_EQ(y[2 * i + 1], sign(std::sin(r.t[i]))) << "t = " << r.t[i];
  }
}

TEST(Sign, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Sign", "s", {{"width", 0}}), ParamError, "block \"s\" (type Sign)",
                   "parameter \"width\": must be in [1, 1e6], got 0");
  Sign::Params p;
  p.width = -1;
  EXPECT_THROW_MSG(Sign{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got -1");
}

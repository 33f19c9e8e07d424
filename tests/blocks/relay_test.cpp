// Relay: the hysteresis of a relay driven by a sine (switching instants against asin times), the
// initial state, equal switching points, a jump past on_point, vectors, a snapshot
// continuation and parameter errors.
#include "blocksim/blocks/relay.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// relay(sin t) with `params`, and its integral.
Diagram sine_relay(const Json& params) {
  Diagram d;
  d.add("Sine", "u");
  d.add("Relay", "r", params);
  d.add("Integrator", "i");
  d.connect("u.y", "r.u");
  d.connect("r.y", "i.u");
  return d;
}

const Json kHysteresis = {
    {"on_point", 0.5}, {"off_point", -0.5}, {"on_value", 3.0}, {"off_value", -1.0}};

}  // namespace

TEST(Relay, HysteresisOfASineSwitchesAtAsinTimes) {
  // Off at the start (u = 0 is between the points); on where sin t rises to 0.5 (pi/6 + 2k pi),
  // off where it falls to -0.5 (7 pi / 6 + 2k pi).
  const Result r = simulate(sine_relay(kHysteresis), tight_options(4 * kPi, 0.01));
  const auto ev = events_of(r, "r");
  ASSERT_EQ(ev.size(), 4u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(ev[2 * k].t, kPi / 6 + 2 * kPi * k, 1e-8) << k;
    EXPECT_EQ(ev[2 * k].what, "zero crossing \"on\" (rising)");
    EXPECT_NEAR(ev[2 * k + 1].t, 7 * kPi / 6 + 2 * kPi * k, 1e-8) << k;
    EXPECT_EQ(ev[2 * k + 1].what, "zero crossing \"off\" (falling)");
  }
  const auto y = r.column("r.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double ph = std::fmod(r.t[i], 2 * kPi);
    if (std::fabs(ph - kPi / 6) < 1e-7 || std::fabs(ph - 7 * kPi / 6) < 1e-7) continue;
    EXPECT_EQ(y[i], ph > kPi / 6 && ph < 7 * kPi / 6 ? 3.0 : -1.0) << "t = " << r.t[i];
  }
  // On for pi in each period (length 2 pi): 2 (3 pi - pi).
  EXPECT_NEAR(r.column("i.y").back(), 4 * kPi, 1e-8);
}

TEST(Relay, InitialStateHoldsOnlyBetweenThePoints) {
  Json on = kHysteresis;
  on["initial_on"] = true;
  const Result r = simulate(sine_relay(on), tight_options(2 * kPi, 0.5));
  const auto ev = events_of(r, "r");
  ASSERT_EQ(ev.size(), 1u);  // on from the start until 7 pi / 6
  EXPECT_NEAR(ev[0].t, 7 * kPi / 6, 1e-8);
  EXPECT_EQ(r.column("r.y").front(), 3.0);
  // initial_on is overridden by an input past a point at the start.
  Diagram d;
  d.add("Constant", "c", {{"value", {-0.7}}});
  d.add("Relay", "r", on);
  d.connect("c.y", "r.u");
  EXPECT_EQ(simulate(d, tight_options(1.0, 0.5)).column("r.y"), (std::vector<double>{-1, -1, -1}));
}

TEST(Relay, EqualPointsSwitchAtThePointOnTakesTheTie) {
  // on_point = off_point = 0: on for u >= 0. u = sin t starts on the point: on.
  const Result r = simulate(sine_relay({}), tight_options(6.0, 0.01));  // before the rise at 2 pi
  const auto ev = events_of(r, "r");
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NEAR(ev[0].t, kPi, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"off\" (falling)");
  EXPECT_EQ(r.column("r.y").front(), 1.0);
  EXPECT_NEAR(r.column("i.y").back(), kPi, 1e-8);
}

TEST(Relay, InputJumpPastOnPointSwitchesAtTheJump) {
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}, {"final", 2.0}});
  d.add("Relay", "r", {{"on_point", 1.0}, {"off_point", -1.0}});
  d.add("Integrator", "i");
  d.connect("s.y", "r.u");
  d.connect("r.y", "i.u");
  const Result r = simulate(d, tight_options(2.0, 0.25));
  EXPECT_EQ(r.column("r.y"), (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1, 1}));
  EXPECT_NEAR(r.column("i.y").back(), 1.0, 1e-10);
}

TEST(Relay, VectorElementsHaveTheirOwnState) {
  Diagram d;
  d.add("Sine", "s");
  d.add("Mux", "mx", {{"widths", {1.0, 1.0}}});
  d.add("Relay", "r", {{"on_point", 0.5}, {"off_point", -0.5}, {"width", 2}, {"initial_on", true}});
  d.add("Gain", "neg", {{"k", -1.0}});
  d.connect("s.y", "mx.u1");
  d.connect("s.y", "neg.u");
  d.connect("neg.y", "mx.u2");  // (sin t, -sin t)
  d.connect("mx.y", "r.u");
  const Result r = simulate(d, tight_options(3.0, 0.0));
  const auto ev = events_of(r, "r");
  ASSERT_EQ(ev.size(), 1u);  // [1] off at pi / 6; [0] stays on (its off point is at 7 pi / 6)
  EXPECT_NEAR(ev[0].t, kPi / 6, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"off[1]\" (falling)");
  const Series& y = r.get("r.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_EQ(y.data[2 * i], 1.0) << r.t[i];
    if (std::fabs(r.t[i] - kPi / 6) > 1e-7) {
      EXPECT_EQ(y.data[2 * i + 1], r.t[i] < kPi / 6 ? 1.0 : 0.0) << r.t[i];
    }
  }
}

TEST(Relay, SnapshotContinuationMatchesTheWholeRun) {
  // t1 = 2 while on (the state is carried across), t1 = 4.5 while off.
  const Diagram d = sine_relay(kHysteresis);
  EXPECT_LT(continuation_error(d, 2.0, 8.0, 0.1, "i.y"), 1e-7);
  EXPECT_LT(continuation_error(d, 4.5, 8.0, 0.1, "r.y"), 1e-12);
}

TEST(Relay, ParameterErrors) {
  EXPECT_THROW_MSG(Relay(Relay::param_table().parse({{"on_point", 0.0}, {"off_point", 0.5}})),
                   ParamError, "off_point", "must be <= on_point = 0", "got 0.5");
  EXPECT_THROW_MSG(Relay(Relay::param_table().parse({{"on_point", "inf"}})), ParamError,
                   "on_point");
  EXPECT_THROW_MSG(Relay(Relay::param_table().parse({{"width", 0}})), ParamError, "width");
}

// Integrator: the plain integrator unchanged; limits against the analytic piecewise solution of
// dx/dt = cos t (held at a limit while u pushes outward, leaving when u changes sign), a start on
// a limit, u reversed by a Step while held; resets by a Pulse (jump), by a sine (continuous), by
// the integrator's own output (a sawtooth), with limits; and parameter errors.
#include "blocksim/blocks/integrator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const double kPi = std::acos(-1.0);

// x' = cos t, x(0) = 0, limited to [-0.5, 0.5]: free until sin t = 0.5, held until cos t < 0,
// free (falling by sin t - 1) until it reaches -0.5 at t = pi, held until cos t > 0, and so on.
double limited_sine(double t) {
  const double a = kPi / 6;
  const double p = std::fmod(t, 2 * kPi), base = t - p;
  if (base == 0.0 && p < a) return std::sin(t);
  if (p < kPi / 2) return 0.5;
  if (p < kPi) return std::sin(t) - 0.5;
  if (p < 1.5 * kPi) return -0.5;
  return std::sin(t) + 0.5;
}

}  // namespace

TEST(Integrator, PlainIntegratorIsUnchanged) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, -2.0}}});
  const Block& b = d.add("Integrator", "i", {{"x0", {0.5, 1.0}}});
  d.connect("c.y", "i.u");
  EXPECT_EQ(b.inputs().size(), 1u);
  EXPECT_EQ(b.num_discrete_states(), 0);
  EXPECT_TRUE(b.zero_crossings().empty());
  EXPECT_TRUE(b.outputs()[0].feedthrough.empty());
  const Result r = simulate(d, tight_options(2.0, 1.0));
  EXPECT_NEAR(r.get("i.y").data[4], 2.5, 1e-12);
  EXPECT_NEAR(r.get("i.y").data[5], -3.0, 1e-12);
  EXPECT_TRUE(r.events.empty());
}

TEST(Integrator, LimitedMatchesAnalyticPiecewiseSolution) {
  Diagram d;
  d.add("Sine", "u", {{"phase", kPi / 2}});  // cos t
  d.add("Integrator", "x", {{"lower", -0.5}, {"upper", 0.5}});
  d.connect("u.y", "x.u");
  const Result r = simulate(d, tight_options(4 * kPi - 0.1, 0.01));
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(x[i], limited_sine(r.t[i]), 1e-8) << "t = " << r.t[i];
  // Reach upper at pi/6, leave it at pi/2 (cos turns negative), reach lower at pi, leave at
  // 3 pi/2, reach upper at 2 pi (sin t + 0.5 = 0.5), leave at 5 pi/2, ...
  const std::vector<std::pair<double, std::string>> expected = {
      {kPi / 6, "zero crossing \"upper\" (rising)"},
      {kPi / 2, "zero crossing \"upper\" (falling)"},
      {kPi, "zero crossing \"lower\" (falling)"},
      {1.5 * kPi, "zero crossing \"lower\" (rising)"},
      {2 * kPi, "zero crossing \"upper\" (rising)"},
      {2.5 * kPi, "zero crossing \"upper\" (falling)"},
      {3 * kPi, "zero crossing \"lower\" (falling)"},
      {3.5 * kPi, "zero crossing \"lower\" (rising)"}};
  ASSERT_EQ(r.events.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(r.events[i].t, expected[i].first, 1e-8) << i;
    EXPECT_EQ(r.events[i].what, expected[i].second) << i;
  }
}

TEST(Integrator, HeldValueIsTheLimitExactly) {
  Diagram d;
  d.add("Constant", "c", {{"value", {2.0}}});
  d.add("Integrator", "x", {{"x0", {0.25}}, {"upper", 1.0}});
  d.connect("c.y", "x.u");
  const Result r = simulate(d, tight_options(2.0, 0.125));
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] > 0.375 + 1e-9) {  // the limit is reached at 0.375 to the root finder's tolerance
      EXPECT_EQ(x[i], 1.0) << "t = " << r.t[i];
    }
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 0.375, 1e-10);
}

TEST(Integrator, ElementsHitTheirLimitsIndependently) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, -1.0}}});
  d.add("Integrator", "x", {{"x0", {0.0, 0.0}}, {"lower", -0.25}, {"upper", 0.5}});
  d.connect("c.y", "x.u");
  const Result r = simulate(d, tight_options(1.0, 0.125));
  const auto& x = r.get("x.y").data;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(x[2 * i], std::min(r.t[i], 0.5), 1e-12) << "t = " << r.t[i];
    EXPECT_NEAR(x[2 * i + 1], std::max(-r.t[i], -0.25), 1e-12) << "t = " << r.t[i];
  }
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, 0.25, 1e-10);
  EXPECT_EQ(r.events[0].what, "zero crossing \"lower[1]\" (falling)");
  EXPECT_NEAR(r.events[1].t, 0.5, 1e-10);
  EXPECT_EQ(r.events[1].what, "zero crossing \"upper[0]\" (rising)");
}

TEST(Integrator, StartOnALimitWithZeroInput) {
  // x0 = upper = 1, u = sin t (0 at the start, then pushing outward): held on [0, pi], then
  // x = 1 + int_pi^t sin = -cos t.
  Diagram d;
  d.add("Sine", "u");
  d.add("Integrator", "x", {{"x0", {1.0}}, {"upper", 1.0}});
  d.connect("u.y", "x.u");
  const Result r = simulate(d, tight_options(2.5 * kPi, 0.01));
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_LT(r.events[0].t, 1e-9);  // x starts moving past upper: held from then on
  EXPECT_EQ(r.events[0].what, "zero crossing \"upper\" (rising)");
  EXPECT_NEAR(r.events[1].t, kPi, 1e-8);
  EXPECT_EQ(r.events[1].what, "zero crossing \"upper\" (falling)");
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double exact = t <= kPi ? 1.0 : -std::cos(t);
    EXPECT_NEAR(x[i], exact, 1e-8) << "t = " << t;
  }
}

TEST(Integrator, InputReversedByAStepWhileHeld) {
  // u = 1 until t = 2, then -1: x = t up to upper = 1 at t = 1, held, then 1 - (t - 2).
  Diagram d;
  d.add("Step", "u", {{"time", 2.0}, {"initial", 1.0}, {"final", -1.0}});
  d.add("Integrator", "x", {{"upper", 1.0}});
  d.connect("u.y", "x.u");
  const Result r = simulate(d, tight_options(3.5, 0.25));
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double exact = t < 1.0 ? t : (t < 2.0 ? 1.0 : 1.0 - (t - 2.0));
    EXPECT_NEAR(x[i], exact, 1e-9) << "t = " << t;
  }
}

TEST(Integrator, ResetOnRisingEdgesOfAPulse) {
  // u = 1, reset = pulse rising at 0.5, 1.5, 2.5 (falling at 1, 2, 3): x = t - last rise.
  Diagram d;
  d.add("Constant", "one");
  d.add("Pulse", "r", {{"phase_delay", 0.5}});
  const Block& b = d.add("Integrator", "x", {{"x0", {0.0}}, {"reset", "rising"}});
  d.connect("one.y", "x.u");
  d.connect("r.y", "x.reset");
  EXPECT_EQ(b.inputs().size(), 2u);
  EXPECT_EQ(b.inputs()[1].name, "reset");
  EXPECT_TRUE(b.outputs()[0].feedthrough.empty());
  const Result r = simulate(d, tight_options(3.0, 0.125));
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double last = t < 0.5 ? 0.0 : 0.5 + std::floor(t - 0.5);
    EXPECT_NEAR(x[i], t - last, 1e-10) << "t = " << t;
  }
}

TEST(Integrator, ResetOnFallingOrEitherEdges) {
  Diagram d;
  d.add("Constant", "one");
  d.add("Pulse", "r", {{"phase_delay", 0.5}});
  d.add("Integrator", "fall", {{"reset", "falling"}});
  d.add("Integrator", "both", {{"reset", "either"}});
  for (const char* n : {"fall", "both"}) {
    d.connect("one.y", std::string(n) + ".u");
    d.connect("r.y", std::string(n) + ".reset");
  }
  const Result r = simulate(d, tight_options(3.0, 0.125));
  const auto xf = r.column("fall.y"), xb = r.column("both.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double last_fall = t < 1.0 ? 0.0 : std::floor(t);
    const double last_edge = t < 0.5 ? 0.0 : 0.5 * std::floor(2 * t);
    EXPECT_NEAR(xf[i], t - last_fall, 1e-10) << "t = " << t;
    EXPECT_NEAR(xb[i], t - last_edge, 1e-10) << "t = " << t;
  }
}

TEST(Integrator, ResetByAContinuousSignal) {
  // reset = sin(t + 0.5), "either": edges at k pi - 0.5, found by the zero crossing.
  Diagram d;
  d.add("Constant", "one");
  d.add("Sine", "r", {{"phase", 0.5}});
  d.add("Integrator", "x", {{"x0", {0.25}}, {"reset", "either"}});
  d.connect("one.y", "x.u");
  d.connect("r.y", "x.reset");
  const Result r = simulate(d, tight_options(7.0, 0.01));
  ASSERT_EQ(r.events.size(), 2u);
  const double e1 = kPi - 0.5, e2 = 2 * kPi - 0.5;
  EXPECT_NEAR(r.events[0].t, e1, 1e-8);
  EXPECT_EQ(r.events[0].what, "zero crossing \"reset\" (falling)");
  EXPECT_NEAR(r.events[1].t, e2, 1e-8);
  EXPECT_EQ(r.events[1].what, "zero crossing \"reset\" (rising)");
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(x[i], 0.25 + (t < e1 ? t : (t < e2 ? t - e1 : t - e2)), 1e-8) << "t = " << t;
  }
}

TEST(Integrator, SawtoothFromItsOwnOutputWithoutAlgebraicLoop) {
  // reset = x - 1 (rising): x climbs at rate 2 and drops to 0 whenever it reaches 1.
  Diagram d;
  d.add("Constant", "two", {{"value", {2.0}}});
  d.add("Constant", "one");
  d.add("Integrator", "x", {{"reset", "rising"}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.connect("two.y", "x.u");
  d.connect("x.y", "err.u1");
  d.connect("one.y", "err.u2");
  d.connect("err.y", "x.reset");
  SimOptions opt = tight_options(3.2, 0.0);
  for (int k = 0; k < 32; ++k) opt.output_times.push_back(0.05 + 0.1 * k);  // off the resets
  const Result r = simulate(d, opt);
  // After each reset the reset signal jumps to -1 (a falling edge, ignored): the engine reports
  // that as a mode refresh ("time event") right after the crossing.
  std::vector<double> resets;
  for (const auto& e : r.events)
    if (e.what == "zero crossing \"reset\" (rising)") resets.push_back(e.t);
  ASSERT_EQ(resets.size(), 6u);
  for (std::size_t k = 0; k < resets.size(); ++k)
    EXPECT_NEAR(resets[k], 0.5 * static_cast<double>(k + 1), 1e-8) << k;
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(x[i], 2.0 * (t - 0.5 * std::floor(2.0 * t)), 1e-8) << "t = " << t;
  }
}

TEST(Integrator, ResetWithLimits) {
  // u = 1, upper = 0.75, reset to 0 on the rising edges at 2 and 4 (pulse period 2, first rise
  // at 2): x = min(t - last reset, 0.75).
  Diagram d;
  d.add("Constant", "one");
  d.add("Pulse", "r", {{"period", 2.0}, {"phase_delay", 2.0}});
  d.add("Integrator", "x", {{"upper", 0.75}, {"reset", "rising"}});
  d.connect("one.y", "x.u");
  d.connect("r.y", "x.reset");
  const Result r = simulate(d, tight_options(5.0, 0.125));
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double since = t - 2.0 * std::floor(t / 2.0);
    EXPECT_NEAR(x[i], std::min(since, 0.75), 1e-9) << "t = " << t;
  }
}

TEST(Integrator, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Integrator", "i", {{"lower", 1.0}, {"upper", 0.0}}), ParamError,
                   "block \"i\" (type Integrator)",
                   "parameter \"upper\": must be greater than lower = 1, got 0");
  EXPECT_THROW_MSG(d.add("Integrator", "i", {{"x0", {0.0, 2.0}}, {"upper", 1.0}}), ParamError,
                   "parameter \"x0\": x0[1] = 2 lies outside [lower, upper] = [-inf, 1]");
  EXPECT_THROW_MSG(
      d.add("Integrator", "i", {{"reset", "rise"}}), ParamError,
      "parameter \"reset\": must be one of none, rising, falling, either, got \"rise\"");
  EXPECT_THROW_MSG(d.add("Integrator", "i", {{"x0", Json::array()}}), ParamError,
                   "parameter \"x0\": must have at least one element");
  Integrator::Params p;
  p.reset = "sometimes";
  EXPECT_THROW_MSG(Integrator{p}, ParamError,
                   "parameter \"reset\": must be one of none, rising, falling, either, got "
                   "\"sometimes\"");
  // With a reset the input must be connected like any other.
  Diagram d2;
  d2.add("Constant", "c");
  d2.add("Integrator", "i", {{"reset", "either"}});
  d2.connect("c.y", "i.u");
  EXPECT_THROW_MSG(Model{d2}, DiagramError, "input i.reset is not connected");
}

// Saturation: corners of a saturated sine against asin times, the integral against its closed
// form, initial modes, input jumps at other blocks' events, ties, vectors and parameter errors.
#include "blocksim/blocks/saturation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const double kPi = std::acos(-1.0);

double clamp(double u, double lo, double hi) { return std::min(std::max(u, lo), hi); }

std::vector<EventRecord> events_of(const Result& r, const std::string& block) {
  std::vector<EventRecord> out;
  for (const auto& e : r.events)
    if (e.block == block) out.push_back(e);
  return out;
}

}  // namespace

TEST(Saturation, SineCornersAtAsinTimes) {
  Diagram d;
  d.add("Sine", "u");
  d.add("Saturation", "sat", {{"lower", -0.5}, {"upper", 0.5}});
  d.connect("u.y", "sat.u");
  const Result r = simulate(d, tight_options(4 * kPi, 0.01));
  // sin t = +-0.5 at t = a, pi - a, pi + a, 2 pi - a (a = asin 0.5) in each period.
  const double a = std::asin(0.5);
  const std::vector<std::pair<double, std::string>> expected = {
      {a, "zero crossing \"upper\" (rising)"},
      {kPi - a, "zero crossing \"upper\" (falling)"},
      {kPi + a, "zero crossing \"lower\" (falling)"},
      {2 * kPi - a, "zero crossing \"lower\" (rising)"}};
  ASSERT_EQ(r.events.size(), 8u);  // no refresh events: u is continuous
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const auto& [t, what] = expected[i % 4];
    EXPECT_NEAR(r.events[i].t, t + 2 * kPi * static_cast<double>(i / 4), 1e-8) << i;
    EXPECT_EQ(r.events[i].what, what) << i;
    EXPECT_EQ(r.events[i].block, "sat");
  }
  const auto y = r.column("sat.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], clamp(std::sin(r.t[i]), -0.5, 0.5), 1e-15) << "t = " << r.t[i];
}

TEST(Saturation, IntegralOfSaturatedSineMatchesClosedForm) {
  // int_0^pi clamp(sin t, -0.5, 0.5) dt = 2 (1 - cos a) + 0.5 (pi - 2 a), a = pi / 6.
  Diagram d;
  d.add("Sine", "u");
  d.add("Saturation", "sat", {{"lower", -0.5}, {"upper", 0.5}});
  d.add("Integrator", "i");
  d.connect("u.y", "sat.u");
  d.connect("sat.y", "i.u");
  const Result r = simulate(d, tight_options(kPi, 0.0));
  EXPECT_NEAR(r.column("i.y").back(), 2.0 - std::sqrt(3.0) + kPi / 3.0, 1e-8);
}

TEST(Saturation, InitialModeComesFromTheInput) {
  Diagram d;
  d.add("Constant", "c", {{"value", {3.0}}});
  d.add("Saturation", "sat");
  d.connect("c.y", "sat.u");
  const Result r = simulate(d, tight_options(1.0, 0.5));
  EXPECT_EQ(r.column("sat.y"), (std::vector<double>{1.0, 1.0, 1.0}));
  EXPECT_TRUE(r.events.empty());
}

TEST(Saturation, InputStepAcrossALimitSwitchesAtTheStep) {
  // A Step from 0 to 2 at t = 1 jumps past upper = 1: no zero crossing can see it; the mode
  // refresh at the step corrects the mode before t = 1 is logged.
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}, {"initial", 0.0}, {"final", 2.0}});
  d.add("Saturation", "sat");
  d.add("Integrator", "i");
  d.connect("s.y", "sat.u");
  d.connect("sat.y", "i.u");
  const Result r = simulate(d, tight_options(2.0, 0.25));
  EXPECT_EQ(r.column("sat.y"), (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1, 1}));
  EXPECT_NEAR(r.column("i.y").back(), 1.0, 1e-10);  // int of 1 over [1, 2], not of 2
}

TEST(Saturation, InputJumpAtAnotherBlocksZeroCrossing) {
  // Sign(sin t) jumps between -1 and +1 at its own zero crossings t = k pi; the saturated value
  // must follow: y = 0.5 sign(sin t), so int_0^{3 pi / 2} y dt = 0.5 pi - 0.25 pi.
  Diagram d;
  d.add("Sine", "u");
  d.add("Sign", "sgn");
  d.add("Saturation", "sat", {{"lower", -0.5}, {"upper", 0.5}});
  d.add("Integrator", "i");
  d.connect("u.y", "sgn.u");
  d.connect("sgn.y", "sat.u");
  d.connect("sat.y", "i.u");
  const Result r = simulate(d, tight_options(1.5 * kPi, 0.01));
  const auto y = r.column("sat.y");
  for (std::size_t i = 1; i < r.t.size(); ++i)
    EXPECT_EQ(y[i], r.t[i] < kPi ? 0.5 : -0.5) << "t = " << r.t[i];
  EXPECT_EQ(y[0], 0.0);  // sign(0) = 0
  EXPECT_NEAR(r.column("i.y").back(), 0.25 * kPi, 1e-8);
}

TEST(Saturation, InputStartingOnALimitLeavesTowardIt) {
  // u = sin t starts exactly on upper = 0. The tie rule makes the zero crossing see the first
  // motion past the limit: y = min(sin t, 0), with the corner found right after t = 0.
  Diagram d;
  d.add("Sine", "u");
  d.add("Saturation", "sat", {{"lower", -2.0}, {"upper", 0.0}});
  d.connect("u.y", "sat.u");
  const Result r = simulate(d, tight_options(5.0, 0.01));
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_LT(r.events[0].t, 1e-9);
  EXPECT_EQ(r.events[0].what, "zero crossing \"upper\" (rising)");
  EXPECT_NEAR(r.events[1].t, kPi, 1e-8);
  EXPECT_EQ(r.events[1].what, "zero crossing \"upper\" (falling)");
  const auto y = r.column("sat.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], std::min(std::sin(r.t[i]), 0.0), 1e-15) << "t = " << r.t[i];
}

TEST(Saturation, ElementsSwitchIndependently) {
  Diagram d;
  d.add("Sine", "a");
  d.add("Sine", "b", {{"amplitude", -2.0}});
  d.add("Mux", "m");
  d.add("Saturation", "sat", {{"width", 2}});
  d.connect("a.y", "m.u1");
  d.connect("b.y", "m.u2");
  d.connect("m.y", "sat.u");
  const Result r = simulate(d, tight_options(2 * kPi, 0.01));
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(r.get("sat.y").data[2 * i], clamp(std::sin(r.t[i]), -1, 1), 1e-15);
    EXPECT_NEAR(r.get("sat.y").data[2 * i + 1], clamp(-2 * std::sin(r.t[i]), -1, 1), 1e-15);
  }
  // Element 0 touches +-1 only tangentially (no crossing); element 1 crosses four times.
  const auto ev = events_of(r, "sat");
  ASSERT_EQ(ev.size(), 4u);
  const double a = std::asin(0.5);
  EXPECT_NEAR(ev[0].t, a, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"lower[1]\" (falling)");
  EXPECT_NEAR(ev[1].t, kPi - a, 1e-8);
  EXPECT_EQ(ev[1].what, "zero crossing \"lower[1]\" (rising)");
  EXPECT_NEAR(ev[2].t, kPi + a, 1e-8);
  EXPECT_EQ(ev[2].what, "zero crossing \"upper[1]\" (rising)");
  EXPECT_NEAR(ev[3].t, 2 * kPi - a, 1e-8);
}

TEST(Saturation, InfiniteLimitIsNoLimit) {
  Diagram d;
  d.add("Sine", "u", {{"amplitude", 3.0}});
  const Block& sat = d.add("Saturation", "sat", {{"lower", "-inf"}, {"upper", 1.0}});
  d.connect("u.y", "sat.u");
  EXPECT_EQ(sat.zero_crossings().size(), 1u);  // no crossing for the infinite side
  const Result r = simulate(d, tight_options(2 * kPi, 0.01));
  const auto y = r.column("sat.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], std::min(3 * std::sin(r.t[i]), 1.0), 1e-15);
  EXPECT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, std::asin(1.0 / 3.0), 1e-8);
}

TEST(Saturation, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Saturation", "s", {{"lower", 1.0}, {"upper", 1.0}}), ParamError,
                   "block \"s\" (type Saturation)",
                   "parameter \"upper\": must be greater than lower = 1, got 1",
                   "Hint: use -inf / inf for a one-sided limit");
  EXPECT_THROW_MSG(d.add("Saturation", "s", {{"lower", "inf"}, {"upper", "inf"}}), ParamError,
                   "parameter \"upper\": must be greater than lower = inf, got inf");
  EXPECT_THROW_MSG(d.add("Saturation", "s", {{"upper", "big"}}), ParamError,
                   "parameter \"upper\": expected a number, got string \"big\"",
                   "write infinity as \"inf\" or \"-inf\"");
  EXPECT_THROW_MSG(d.add("Saturation", "s", {{"width", 0}}), ParamError,
                   "parameter \"width\": must be in [1, 1e6], got 0");
  Saturation::Params p;
  p.width = 0;
  EXPECT_THROW_MSG(Saturation{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got 0");
  p.width = 1;
  p.lower = 2.0;
  EXPECT_THROW_MSG(Saturation{p}, ParamError, "must be greater than lower = 2, got 1");
}

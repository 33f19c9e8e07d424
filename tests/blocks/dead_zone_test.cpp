// DeadZone: output of a sine against the closed form, edges of the zone against asin times, the
// integral against its closed form, a jump across the zone, and parameter errors.
#include "blocksim/blocks/dead_zone.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const double kPi = std::acos(-1.0);

double dead_zone(double u, double s, double e) { return u > e ? u - e : (u < s ? u - s : 0.0); }

}  // namespace

TEST(DeadZone, SineEdgesAtAsinTimes) {
  Diagram d;
  d.add("Sine", "u");
  d.add("DeadZone", "dz", {{"start", -0.25}, {"end", 0.5}});
  d.connect("u.y", "dz.u");
  const Result r = simulate(d, tight_options(2 * kPi, 0.01));
  const double a = std::asin(0.5), b = std::asin(0.25);
  const std::vector<std::pair<double, std::string>> expected = {
      {a, "zero crossing \"end\" (rising)"},
      {kPi - a, "zero crossing \"end\" (falling)"},
      {kPi + b, "zero crossing \"start\" (falling)"},
      {2 * kPi - b, "zero crossing \"start\" (rising)"}};
  ASSERT_EQ(r.events.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(r.events[i].t, expected[i].first, 1e-8) << i;
    EXPECT_EQ(r.events[i].what, expected[i].second) << i;
  }
  const auto y = r.column("dz.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], dead_zone(std::sin(r.t[i]), -0.25, 0.5), 1e-15) << "t = " << r.t[i];
}

TEST(DeadZone, IntegralMatchesClosedForm) {
  // int_0^pi dz(sin t) dt = int_a^{pi - a} (sin t - 0.5) dt = 2 cos a - 0.5 (pi - 2 a), a = pi/6.
  Diagram d;
  d.add("Sine", "u");
  d.add("DeadZone", "dz");
  d.add("Integrator", "i");
  d.connect("u.y", "dz.u");
  d.connect("dz.y", "i.u");
  const Result r = simulate(d, tight_options(kPi, 0.0));
  EXPECT_NEAR(r.column("i.y").back(), std::sqrt(3.0) - kPi / 3.0, 1e-8);
}

TEST(DeadZone, JumpAcrossTheZoneSwitchesAtTheStep) {
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}, {"initial", -2.0}, {"final", 2.0}});
  d.add("DeadZone", "dz", {{"start", -1.0}, {"end", 1.5}});
  d.connect("s.y", "dz.u");
  const Result r = simulate(d, tight_options(2.0, 0.5));
  EXPECT_EQ(r.column("dz.y"), (std::vector<double>{-1.0, -1.0, 0.5, 0.5, 0.5}));
}

TEST(DeadZone, ZeroWidthZoneIsAnOffset) {
  Diagram d;
  d.add("Sine", "u");
  d.add("DeadZone", "dz", {{"start", 0.5}, {"end", 0.5}});
  d.connect("u.y", "dz.u");
  const Result r = simulate(d, tight_options(2 * kPi, 0.01));
  const auto y = r.column("dz.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], std::sin(r.t[i]) - 0.5, 1e-15) << "t = " << r.t[i];
}

TEST(DeadZone, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("DeadZone", "dz", {{"start", 1.0}, {"end", 0.0}}), ParamError,
                   "block \"dz\" (type DeadZone)",
                   "parameter \"end\": must be >= start = 1, got 0");
  EXPECT_THROW_MSG(d.add("DeadZone", "dz", {{"end", "inf"}}), ParamError,
                   "parameter \"end\": expected a number, got string \"inf\"");
  EXPECT_THROW_MSG(d.add("DeadZone", "dz", {{"width", 0}}), ParamError,
                   "parameter \"width\": must be in [1, 1e6], got 0");
  DeadZone::Params p;
  p.start = -kInfinity;
  EXPECT_THROW_MSG(DeadZone{p}, ParamError, "parameter \"start\": must be finite, got -inf");
  p.start = 0.0;
  p.end = kInfinity;
  EXPECT_THROW_MSG(DeadZone{p}, ParamError, "parameter \"end\": must be finite, got inf");
  p.end = 0.5;
  p.width = 0;
  EXPECT_THROW_MSG(DeadZone{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got 0");
}

// CoulombViscousFriction: y = c sign(u) + v u for a sine velocity, the jumps located at the zero
// crossings, y(0) = 0, the integral against its closed form, a snapshot continuation and
// parameter errors.
#include "blocksim/blocks/coulomb_viscous_friction.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

double sign(double u) { return u > 0 ? 1.0 : (u < 0 ? -1.0 : 0.0); }

// friction(u) of u = sin(t + phase) with coulomb 0.5, viscous 2, and its integral.
Diagram sine_friction(double phase) {
  Diagram d;
  d.add("Sine", "u", {{"phase", phase}});
  d.add("CoulombViscousFriction", "f", {{"coulomb", 0.5}, {"viscous", 2.0}});
  d.add("Integrator", "i");
  d.connect("u.y", "f.u");
  d.connect("f.y", "i.u");
  return d;
}

}  // namespace

TEST(CoulombViscousFriction, JumpsAtTheZeroCrossingsOfTheVelocity) {
  const Result r = simulate(sine_friction(0.5), tight_options(7.0, 0.01));
  const auto ev = events_of(r, "f");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].t, kPi - 0.5, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"negative\" (falling)");
  EXPECT_NEAR(ev[1].t, 2 * kPi - 0.5, 1e-8);
  EXPECT_EQ(ev[1].what, "zero crossing \"positive\" (rising)");
  const auto y = r.column("f.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double u = std::sin(r.t[i] + 0.5);
    if (std::fabs(u) > 1e-7) {
      EXPECT_NEAR(y[i], 0.5 * sign(u) + 2 * u, 1e-12) << r.t[i];
    }
  }
  // int_0^7 = 0.5 ((pi - 0.5) - pi + (7 - 2 pi + 0.5)) + 2 (cos 0.5 - cos 7.5), to the
  // integrator's global error (2e-8 measured).
  EXPECT_NEAR(r.column("i.y").back(), 0.5 * (7 - 2 * kPi) + 2 * (std::cos(0.5) - std::cos(7.5)),
              1e-7);
}

TEST(CoulombViscousFriction, ZeroAtZeroVelocity) {
  Diagram d;
  d.add("Constant", "u", {{"value", {0.0, 2.0, -1.0}}});
  d.add("CoulombViscousFriction", "f", {{"coulomb", 0.5}, {"viscous", 0.25}, {"width", 3}});
  d.connect("u.y", "f.u");
  const Result r = simulate(d, tight_options(1.0, 1.0));
  EXPECT_EQ(r.get("f.y").data, (std::vector<double>{0, 1, -0.75, 0, 1, -0.75}));
}

TEST(CoulombViscousFriction, SnapshotContinuationMatchesTheWholeRun) {
  EXPECT_LT(continuation_error(sine_friction(0.5), 2.0, 7.0, 0.1, "i.y"), 1e-7);
}

TEST(CoulombViscousFriction, ParameterErrors) {
  const auto& t = CoulombViscousFriction::param_table();
  EXPECT_THROW_MSG(CoulombViscousFriction(t.parse({{"coulomb", -1.0}})), ParamError, "coulomb");
  EXPECT_THROW_MSG(CoulombViscousFriction(t.parse({{"viscous", -1.0}})), ParamError, "viscous");
  EXPECT_THROW_MSG(CoulombViscousFriction(t.parse({{"width", 0}})), ParamError, "width");
}

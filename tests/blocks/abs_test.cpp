// Abs: |sin t| against the closed form, crossings at k pi, the integral 4 over two half waves,
// a start exactly at 0 moving either way, a jump across 0, and parameter errors.
#include "blocksim/blocks/abs.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const double kPi = std::acos(-1.0);

}  // namespace

TEST(Abs, SineIsFoldedWithCrossingsAtMultiplesOfPi) {
  // u = 2 sin(t + 1): zeros at k pi - 1.
  Diagram d;
  d.add("Sine", "u", {{"amplitude", 2.0}, {"phase", 1.0}});
  d.add("Abs", "a");
  d.connect("u.y", "a.u");
  const Result r = simulate(d, tight_options(7.0, 0.01));
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, kPi - 1.0, 1e-8);
  EXPECT_EQ(r.events[0].what, "zero crossing \"zero\" (falling)");
  EXPECT_NEAR(r.events[1].t, 2 * kPi - 1.0, 1e-8);
  EXPECT_EQ(r.events[1].what, "zero crossing \"zero\" (rising)");
  const auto y = r.column("a.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], std::fabs(2.0 * std::sin(r.t[i] + 1.0)), 1e-15) << "t = " << r.t[i];
}

TEST(Abs, IntegralOverTwoHalfWaves) {
  Diagram d;
  d.add("Sine", "u");
  d.add("Abs", "a");
  d.add("Integrator", "i");
  d.connect("u.y", "a.u");
  d.connect("a.y", "i.u");
  const Result r = simulate(d, tight_options(2 * kPi, 0.0));
  EXPECT_NEAR(r.column("i.y").back(), 4.0, 1e-7);  // solver error ~1e-8 at rtol = 1e-10
}

TEST(Abs, StartingAtZeroEitherWay) {
  // -sin t starts at exactly 0 and goes negative: the tie rule sees it at once.
  Diagram d;
  d.add("Sine", "up");
  d.add("Sine", "down", {{"amplitude", -1.0}});
  d.add("Abs", "a");
  d.add("Abs", "b");
  d.connect("up.y", "a.u");
  d.connect("down.y", "b.u");
  const Result r = simulate(d, tight_options(3.0, 0.01));
  const auto ya = r.column("a.y"), yb = r.column("b.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(ya[i], std::fabs(std::sin(r.t[i])), 1e-15) << "t = " << r.t[i];
    EXPECT_NEAR(yb[i], std::fabs(std::sin(r.t[i])), 1e-15) << "t = " << r.t[i];
  }
}

TEST(Abs, JumpAcrossZeroSwitchesAtTheStep) {
  Diagram d;
  d.add("Step", "s", {{"time", 0.5}, {"initial", 3.0}, {"final", -2.0}});
  d.add("Abs", "a");
  d.connect("s.y", "a.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.5;
  EXPECT_EQ(simulate(d, opt).column("a.y"), (std::vector<double>{3.0, 2.0, 2.0}));
}

TEST(Abs, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Abs", "a", {{"width", 0}}), ParamError, "block \"a\" (type Abs)",
                   "parameter \"width\": must be in [1, 1e6], got 0");
  Abs::Params p;
  p.width = 0;
  EXPECT_THROW_MSG(Abs{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got 0");
}

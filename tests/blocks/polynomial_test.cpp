// Polynomial: Horner evaluation against explicit formulas, a cubic with a clamp through its
// three roots, the identity with QuadraticMap (one code path), and parameter errors.
#include "blocksim/blocks/polynomial.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// x = x0 + t into block `type` with `params`; x_dot = 1 connected.
Result ramp_through(const std::string& type, const Json& params, double x0, double t_end) {
  Diagram d;
  d.add("Constant", "one");
  d.add("Integrator", "x", {{"x0", {x0}}});
  d.add(type, "map", params);
  d.connect("one.y", "x.u");
  d.connect("x.y", "map.x");
  d.connect("one.y", "map.x_dot");
  SimOptions o;
  o.t_end = t_end;
  o.output_step = 0.01;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  return simulate(d, o);
}

}  // namespace

TEST(Polynomial, HornerValueAndDerivative) {
  // 2x^4 - 3x^3 + 0.5x - 7 and its derivative 8x^3 - 9x^2 + 0.5, relative 1e-14.
  const std::vector<double> c{2.0, -3.0, 0.0, 0.5, -7.0};
  for (double x : {-2.5, -1.0, 0.0, 0.3, 1.0, 4.0}) {
    double v, d;
    ClampedPolynomial::evaluate(c, x, &v, &d);
    const double v_ref = 2 * std::pow(x, 4) - 3 * std::pow(x, 3) + 0.5 * x - 7;
    const double d_ref = 8 * std::pow(x, 3) - 9 * x * x + 0.5;
    EXPECT_NEAR(v, v_ref, 1e-14 * std::max(1.0, std::fabs(v_ref))) << "x = " << x;
    EXPECT_NEAR(d, d_ref, 1e-14 * std::max(1.0, std::fabs(d_ref))) << "x = " << x;
  }
  double v, d;
  ClampedPolynomial::evaluate({3.0}, 5.0, &v, &d);  // a constant
  EXPECT_EQ(v, 3.0);
  EXPECT_EQ(d, 0.0);
}

TEST(Polynomial, DefaultIsTheIdentity) {
  const Result r = ramp_through("Polynomial", Json::object(), -1.0, 2.0);
  const auto x = r.column("x.y"), y = r.column("map.y"), s = r.column("map.slope");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(y[i], x[i], 1e-15);
    EXPECT_EQ(s[i], 1.0);
  }
}

TEST(Polynomial, ClampedCubicThroughItsRoots) {
  // p = x^3 - 2x + 1 = (x - 1)(x^2 + x - 1): roots -1.618, 0.618, 1. With lower = 0 and x = t - 2
  // on [0, 4]: clamped at the start, released at x = -phi, clamped at 1/phi, released at 1.
  const double phi = (1 + std::sqrt(5.0)) / 2;
  const Result r =
      ramp_through("Polynomial", {{"coeffs", {1.0, 0.0, -2.0, 1.0}}, {"lower", 0.0}}, -2.0, 4.0);
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_NEAR(r.events[0].t, 2 - phi, 1e-9);
  EXPECT_NEAR(r.events[1].t, 2 + 1 / phi, 1e-9);
  EXPECT_NEAR(r.events[2].t, 3.0, 1e-9);
  EXPECT_EQ(r.events[0].what, "zero crossing \"lower\" (rising)");
  const auto x = r.column("x.y"), y = r.column("map.y");
  const auto slope = r.column("map.slope"), rate = r.column("map.rate");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double v = x[i] * x[i] * x[i] - 2 * x[i] + 1;
    const bool clamped = v < 0;
    EXPECT_NEAR(y[i], std::max(v, 0.0), 1e-9) << "t = " << r.t[i];
    EXPECT_NEAR(slope[i], clamped ? 0.0 : 3 * x[i] * x[i] - 2, 1e-9) << "t = " << r.t[i];
    EXPECT_NEAR(rate[i], slope[i], 1e-15);
  }
}

TEST(Polynomial, IsQuadraticMapWithTheSameCoefficients) {
  // One code path: identical results, bit for bit, including the clamp events.
  const Result q = ramp_through("QuadraticMap", {{"lower", 0.0}}, 0.0, 4.0);
  const Result p =
      ramp_through("Polynomial", {{"coeffs", {1.374, -5.138, 2.778}}, {"lower", 0.0}}, 0.0, 4.0);
  ASSERT_EQ(q.t, p.t);
  for (const char* s : {"map.y", "map.slope", "map.rate"}) EXPECT_EQ(q.column(s), p.column(s));
  ASSERT_EQ(q.events.size(), p.events.size());
  for (std::size_t i = 0; i < q.events.size(); ++i) EXPECT_EQ(q.events[i].t, p.events[i].t);
}

TEST(Polynomial, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Polynomial", "p", {{"coeffs", Json::array()}}), ParamError,
                   "block \"p\" (type Polynomial)",
                   "parameter \"coeffs\": must have at least one coefficient",
                   "descending powers as in MATLAB polyval");
  EXPECT_THROW_MSG(d.add("Polynomial", "p", {{"lower", "inf"}}), ParamError,
                   "parameter \"lower\": must be below +inf");
  EXPECT_THROW_MSG(d.add("Polynomial", "p", {{"coeffs", {1.0, "inf"}}}), ParamError,
                   "parameter \"coeffs[1]\": expected a number");
}

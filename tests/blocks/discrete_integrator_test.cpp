// DiscreteIntegrator: the three rules against their recursions on a sampled sine, the initial
// output, limits, gain; forward Euler in a feedback loop against the closed form (1 - a K T)^k;
// backward Euler alone in a loop is algebraic; a snapshot continuation; parameter errors.
#include "blocksim/blocks/discrete_integrator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "continuation_support.hpp"
#include "discrete_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using discrete_test::hit;

namespace {
Diagram sine_into(const Json& params) {
  Diagram d;
  d.add("Sine", "u", {{"frequency", 2.0}, {"bias", 0.3}});
  d.add("DiscreteIntegrator", "di", params);
  d.connect("u.y", "di.u");
  return d;
}
double u_at(double t) { return 0.3 + std::sin(2.0 * t); }
}  // namespace

TEST(DiscreteIntegrator, RulesMatchTheirRecursions) {
  const double T = 0.1, K = 1.5, offset = 0.02;
  const int n = 60;
  for (const char* method : {"forward_euler", "backward_euler", "trapezoidal"}) {
    for (double upper : {kInfinity, 0.4}) {
      Json p = {
          {"method", method}, {"gain", K}, {"sample_time", T}, {"offset", offset}, {"x0", -0.2}};
      if (upper < kInfinity) p["upper"] = upper;
      const Result r = simulate(sine_into(p), discrete_test::at_hits(offset, T, n));
      const auto y = r.column("di.y");
      EXPECT_EQ(y[0], -0.2);
      double yk = -0.2;
      for (int k = 0; k < n; ++k) {
        if (k > 0) {
          const double now = u_at(hit(offset, T, k)), before = u_at(hit(offset, T, k - 1));
          const std::string m = method;
          const double inc = m == "forward_euler"    ? before
                             : m == "backward_euler" ? now
                                                     : 0.5 * (now + before);
          yk = std::min(yk + K * T * inc, upper);
        }
        EXPECT_NEAR(y[2 * k], yk, 1e-13) << method << " upper " << upper << " hit " << k;
        EXPECT_EQ(y[2 * k + 1], y[2 * k]) << method << " held after hit " << k;
      }
      if (upper < kInfinity) {
        EXPECT_EQ(*std::max_element(y.begin(), y.end()), upper) << method;
      }
    }
  }
}

TEST(DiscreteIntegrator, ForwardEulerLoopAndAlgebraicBackwardEuler) {
  // y[k] = y[k-1] + K T (-a y[k-1]) = (1 - a K T)^k x0.
  auto loop = [](const char* method) {
    Diagram d;
    d.add("DiscreteIntegrator", "di",
          {{"method", method}, {"gain", 2.0}, {"sample_time", 0.1}, {"x0", 1.0}});
    d.add("Gain", "a", {{"k", -3.0}});
    d.connect("di.y", "a.u");
    d.connect("a.y", "di.u");
    return d;
  };
  EXPECT_THROW_MSG(Model{loop("backward_euler")}, DiagramError, "algebraic loop");
  const Result r = simulate(loop("forward_euler"), discrete_test::at_hits(0.0, 0.1, 20));
  const auto y = r.column("di.y");
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(y[2 * k], std::pow(0.4, k), 1e-15) << k;
}

TEST(DiscreteIntegrator, SnapshotContinuationMatchesTheWholeRun) {
  const Diagram d = sine_into({{"method", "trapezoidal"}, {"sample_time", 0.1}, {"lower", -0.1}});
  const auto s = continuation_test::split_at(d, discrete_test::at_hits(0.0, 0.1, 40), 1.27);
  EXPECT_EQ(continuation_test::gap(s, "di.y"), 0.0);  // between hits: bitwise
}

TEST(DiscreteIntegrator, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("DiscreteIntegrator", "di", Json::object()), ParamError,
                   "block \"di\" (type DiscreteIntegrator)",
                   "parameter \"sample_time\": missing required parameter");
  EXPECT_THROW_MSG(d.add("DiscreteIntegrator", "di", {{"sample_time", 0.1}, {"method", "euler"}}),
                   ParamError, "parameter \"method\"", "forward_euler");
  EXPECT_THROW_MSG(
      d.add("DiscreteIntegrator", "di", {{"sample_time", 0.1}, {"lower", 1.0}, {"upper", 0.0}}),
      ParamError, "parameter \"upper\": must be greater than lower = 1, got 0");
  EXPECT_THROW_MSG(
      d.add("DiscreteIntegrator", "di", {{"sample_time", 0.1}, {"x0", 2.0}, {"upper", 1.0}}),
      ParamError, "parameter \"x0\": must be within [lower, upper] = [-inf, 1], got 2");
}

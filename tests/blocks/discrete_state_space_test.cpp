// DiscreteStateSpace: a MIMO system with feedthrough and an initial state against the
// recursion computed independently (Eigen), held between hits; a sampled static gain; a
// snapshot continuation between hits; shape errors.
#include "blocksim/blocks/discrete_state_space.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "continuation_support.hpp"
#include "discrete_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using discrete_test::hit;

namespace {
const Json kA = {{0.9, 0.2}, {-0.1, 0.7}};
const Json kB = {{1.0, 0.0}, {0.5, -1.0}};
const Json kC = {{1.0, -1.0}, {0.0, 2.0}};
const Json kD = {{0.0, 0.3}, {0.0, 0.0}};

Diagram mimo() {
  Diagram d;
  d.add("Sine", "u1");
  d.add("Step", "u2", {{"time", 0.35}});
  d.add("Mux", "m", {{"widths", {1.0, 1.0}}});
  d.add("DiscreteStateSpace", "ss",
        {{"A", kA},
         {"B", kB},
         {"C", kC},
         {"D", kD},
         {"x0", {1.0, -0.5}},
         {"sample_time", 0.2},
         {"offset", 0.05}});
  d.connect("u1.y", "m.u1");
  d.connect("u2.y", "m.u2");
  d.connect("m.y", "ss.u");
  return d;
}
}  // namespace

TEST(DiscreteStateSpace, MimoRecursionWithFeedthroughAndInitialState) {
  Eigen::Matrix2d A, B, C, D;
  A << 0.9, 0.2, -0.1, 0.7;
  B << 1.0, 0.0, 0.5, -1.0;
  C << 1.0, -1.0, 0.0, 2.0;
  D << 0.0, 0.3, 0.0, 0.0;
  const int n = 30;
  const Result r = simulate(mimo(), discrete_test::at_hits(0.05, 0.2, n));
  const auto y0 = r.column("ss.y", 0), y1 = r.column("ss.y", 1);
  Eigen::Vector2d x(1.0, -0.5);
  for (int k = 0; k < n; ++k) {
    const double t = hit(0.05, 0.2, k);
    const Eigen::Vector2d u(std::sin(t), t >= 0.35 ? 1.0 : 0.0);
    const Eigen::Vector2d y = C * x + D * u;
    EXPECT_NEAR(y0[2 * k], y(0), 1e-12) << "hit " << k;
    EXPECT_NEAR(y1[2 * k], y(1), 1e-12) << "hit " << k;
    EXPECT_EQ(y0[2 * k + 1], y0[2 * k]) << "held after hit " << k;
    x = A * x + B * u;
  }
  EXPECT_NEAR(y0[0], 1.5, 1e-15);  // C x0 + D u(0.05), u2 = 0
}

TEST(DiscreteStateSpace, StaticGainIsSampled) {
  Diagram d;
  d.add("Sine", "u");
  d.add("DiscreteStateSpace", "g", {{"A", Json::array()}, {"D", {{3.0}}}, {"sample_time", 0.5}});
  d.connect("u.y", "g.u");
  const Result r = simulate(d, discrete_test::at_hits(0.0, 0.5, 8));
  const auto y = r.column("g.y");
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(y[2 * k], 3.0 * std::sin(hit(0.0, 0.5, k))) << k;
    EXPECT_EQ(y[2 * k + 1], y[2 * k]) << k;
  }
}

TEST(DiscreteStateSpace, SnapshotContinuationMatchesTheWholeRun) {
  const auto s = continuation_test::split_at(mimo(), discrete_test::at_hits(0.05, 0.2, 25), 2.11);
  EXPECT_EQ(continuation_test::gap(s, "ss.y", 0), 0.0);  // between hits: bitwise
  EXPECT_EQ(continuation_test::gap(s, "ss.y", 1), 0.0);
}

TEST(DiscreteStateSpace, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("DiscreteStateSpace", "s", Json::object()), ParamError,
                   "block \"s\" (type DiscreteStateSpace)",
                   "parameter \"sample_time\": missing required parameter");
  EXPECT_THROW_MSG(d.add("DiscreteStateSpace", "s", {{"A", kA}, {"sample_time", 0.1}}), ParamError,
                   "parameter \"B\": must have 2 rows (as A), got 1x1");
  EXPECT_THROW_MSG(
      d.add("DiscreteStateSpace", "s",
            {{"A", kA}, {"B", kB}, {"C", kC}, {"D", kD}, {"x0", {1.0}}, {"sample_time", 0.1}}),
      ParamError, "parameter \"x0\": must have 2 elements (the states), got 1");
}

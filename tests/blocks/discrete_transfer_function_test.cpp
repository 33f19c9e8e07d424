// DiscreteTransferFunction: step and sine responses against the difference equation written
// independently from num/den (descending powers of z), held between hits, the DC gain, direct
// feedthrough (biproper: same-instant input; a loop through it alone is an algebraic loop), a
// snapshot continuation between hits, and parameter errors.
#include "blocksim/blocks/discrete_transfer_function.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "continuation_support.hpp"
#include "discrete_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using discrete_test::hit;

TEST(DiscreteTransferFunction, StepResponseIsTheDifferenceEquation) {
  // H(z) = (0.5 z + 0.2) / (2 z^2 - 2.4 z + 1): y[k] = 1.2 y[k-1] - 0.5 y[k-2] + 0.25 u[k-1]
  // + 0.1 u[k-2], u = 1 from t = 0; DC gain 0.35 / 0.3.
  Diagram d;
  d.add("Constant", "u", {{"value", {1.0}}});
  d.add("DiscreteTransferFunction", "h",
        {{"num", {0.5, 0.2}}, {"den", {2.0, -2.4, 1.0}}, {"sample_time", 0.1}});
  d.connect("u.y", "h.u");
  const int n = 120;
  const Result r = simulate(d, discrete_test::at_hits(0.0, 0.1, n));
  const auto y = r.column("h.y");
  double y1 = 0, y2 = 0;  // y[k-1], y[k-2]; u[k-1], u[k-2] are 1 from k = 1, 2 on
  for (int k = 0; k < n; ++k) {
    const double yk = 1.2 * y1 - 0.5 * y2 + 0.25 * (k >= 1) + 0.1 * (k >= 2);
    EXPECT_NEAR(y[2 * k], yk, 1e-12) << "hit " << k;
    EXPECT_EQ(y[2 * k + 1], y[2 * k]) << "held after hit " << k;
    y2 = y1;
    y1 = yk;
  }
  EXPECT_NEAR(y.back(), 0.35 / 0.3, 1e-6);  // settled: |poles| = sqrt(0.5)
}

TEST(DiscreteTransferFunction, BiproperFeedsThroughTheSampledInput) {
  // H(z) = (2 z - 1) / (z - 0.3): y[k] = 0.3 y[k-1] + 2 u[k] - u[k-1], u = sin(t) at the hits.
  Diagram d;
  d.add("Sine", "u");
  d.add("DiscreteTransferFunction", "h",
        {{"num", {2.0, -1.0}}, {"den", {1.0, -0.3}}, {"sample_time", 0.25}, {"offset", 0.1}});
  d.connect("u.y", "h.u");
  const int n = 40;
  const Result r = simulate(d, discrete_test::at_hits(0.1, 0.25, n));
  const auto y = r.column("h.y");
  double y1 = 0, u1 = 0;
  for (int k = 0; k < n; ++k) {
    const double uk = std::sin(hit(0.1, 0.25, k));
    const double yk = 0.3 * y1 + 2.0 * uk - u1;
    EXPECT_NEAR(y[2 * k], yk, 1e-12) << "hit " << k;
    EXPECT_EQ(y[2 * k + 1], y[2 * k]) << "held after hit " << k;
    y1 = yk;
    u1 = uk;
  }
  DiscreteTransferFunction::Params p;
  p.num = {2.0, -1.0};
  p.sample_time = 0.25;
  EXPECT_EQ(DiscreteTransferFunction(p).outputs()[0].feedthrough.size(), 1u);
  p.num = {1.0};
  EXPECT_TRUE(DiscreteTransferFunction(p).outputs()[0].feedthrough.empty());
}

TEST(DiscreteTransferFunction, LoopThroughABiproperOneAloneIsAlgebraic) {
  auto loop = [](std::vector<double> num) {
    Diagram d;
    d.add("Constant", "one");
    d.add("Sum", "e", {{"signs", "+-"}});
    d.add("DiscreteTransferFunction", "h",
          {{"num", num}, {"den", {1.0, -0.5}}, {"sample_time", 1.0}});
    d.connect("one.y", "e.u1");
    d.connect("h.y", "e.u2");
    d.connect("e.y", "h.u");
    return d;
  };
  EXPECT_THROW_MSG(Model{loop({1.0, 0.0})}, DiagramError, "algebraic loop");
  // Strictly proper: y[k] = 0.5 y[k-1] + (1 - y[k-1]) = 1 - 0.5 y[k-1], y -> 2/3.
  SimOptions o;
  o.t_end = 6.0;
  o.output_times = {0.5, 1.5, 2.5, 3.5, 4.5, 5.5};
  const auto y = simulate(loop({1.0}), o).column("h.y");
  double yk = 0;
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(y[k], yk, 1e-15) << k;
    yk = 1.0 - 0.5 * yk;
  }
}

TEST(DiscreteTransferFunction, SnapshotContinuationMatchesTheWholeRun) {
  Diagram d;
  d.add("Sine", "u", {{"frequency", 3.0}});
  d.add("DiscreteTransferFunction", "h",
        {{"num", {1.0, 0.5}}, {"den", {1.0, -1.1, 0.3}}, {"sample_time", 0.1}});
  d.add("Integrator", "i");
  d.connect("u.y", "h.u");
  d.connect("h.y", "i.u");
  SimOptions o = discrete_test::at_hits(0.0, 0.1, 40);
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const auto s = continuation_test::split_at(d, o, 1.73);  // between hits
  EXPECT_LT(continuation_test::gap(s, "h.y"), 1e-12);
  EXPECT_LT(continuation_test::gap(s, "i.y"), 1e-9);
}

TEST(DiscreteTransferFunction, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("DiscreteTransferFunction", "h", {{"num", {1.0}}}), ParamError,
                   "block \"h\" (type DiscreteTransferFunction)",
                   "parameter \"sample_time\": missing required parameter");
  EXPECT_THROW_MSG(d.add("DiscreteTransferFunction", "h",
                         {{"num", {1.0, 0.0, 1.0}}, {"den", {1.0, 0.5}}, {"sample_time", 0.1}}),
                   ParamError, "parameter \"num\": improper transfer function",
                   "causal system needs deg num <= deg den");
  EXPECT_THROW_MSG(
      d.add("DiscreteTransferFunction", "h", {{"den", {0.0, 1.0}}, {"sample_time", 0.1}}),
      ParamError, "parameter \"den\": leading coefficient is zero", "descending powers of z");
  EXPECT_THROW_MSG(d.add("DiscreteTransferFunction", "h", {{"sample_time", -1.0}}), ParamError,
                   "parameter \"sample_time\"");
}

// Sampled-data and multirate linearisation (blocksim/linearize.hpp, linearize_sampled.cpp)
// against closed forms: the ZOH discretisation of 1/(s + a), a sampled PI loop around it, the
// conversions of a first-order discrete transfer function (zoh and tustin, to continuous time
// and to other rates), a DiscreteIntegrator's minimal model; the refusals, naming the block.
// The conversions themselves (discretize.hpp) against the same closed forms and round trips.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/linearize.hpp"
#include "discretize.hpp"
#include "linear_response.hpp"
#include "test_support.hpp"

using namespace blocksim;
using cd = std::complex<double>;

namespace {

constexpr double kA = 3.0, kTs = 0.1;

LinearizeOptions at_start(double sample_time = 0.0, const std::string& method = "zoh") {
  LinearizeOptions o;
  o.at_start = true;
  o.sample_time = sample_time;
  o.method = method;
  return o;
}

SimOptions options() {
  SimOptions o;
  o.t_end = 1.0;
  return o;
}

// u -> ZeroOrderHold(Ts) -> 1 / (s + a)
Diagram held_lag() {
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("ZeroOrderHold", "hold", {{"sample_time", kTs}});
  d.add("TransferFunction", "lag", {{"num", {1.0}}, {"den", {1.0, kA}}});
  d.connect("u.y", "hold.u");
  d.connect("hold.y", "lag.u");
  return d;
}

// A first-order discrete transfer function b / (z - a) at period T, from a constant.
Diagram discrete_lag(double b, double a, double T) {
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("DiscreteTransferFunction", "g", {{"num", {b}}, {"den", {1.0, -a}}, {"sample_time", T}});
  d.connect("u.y", "g.u");
  return d;
}

}  // namespace

TEST(LinearizeSampled, AHeldLagIsItsZohDiscretisation) {
  const LinearModel lm = linearize(Model(held_lag()), {"u.y"}, {"lag.y"}, options(), at_start(kTs));
  EXPECT_EQ(lm.sample_time, kTs);
  EXPECT_EQ(lm.method, "zoh");
  ASSERT_EQ(lm.states, std::vector<std::string>{"lag"});  // the hold keeps no state
  const double e = std::exp(-kA * kTs);
  EXPECT_NEAR(lm.A[0], e, 1e-15);
  EXPECT_NEAR(lm.B[0] * lm.C[0], (1.0 - e) / kA, 1e-15);
  EXPECT_EQ(lm.D[0], 0.0);
}

TEST(LinearizeSampled, AHeldLagInContinuousTimeIsTheLag) {
  const LinearModel lm = linearize(Model(held_lag()), {"u.y"}, {"lag.y"}, options(), at_start());
  EXPECT_EQ(lm.sample_time, 0.0);
  EXPECT_EQ(lm.method, "zoh");
  ASSERT_EQ(lm.states.size(), 1u);
  EXPECT_NEAR(lm.A[0], -kA, 1e-15);
  EXPECT_NEAR(lm.B[0] * lm.C[0], 1.0, 1e-15);  // no longer B = 0: the hold passes with gain 1
}

TEST(LinearizeSampled, ASampledPiLoopIsTheClosedLoopOfItsDiscretePieces) {
  // PI at Ts (forward Euler: C(z) = kp + ki Ts / (z - 1)) -> hold -> 1 / (s + a), closed.
  const double kp = 2.0, ki = 5.0;
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("PID", "pi", {{"kp", kp}, {"ki", ki}, {"sample_time", kTs}});
  d.add("ZeroOrderHold", "hold", {{"sample_time", kTs}});
  d.add("TransferFunction", "lag", {{"num", {1.0}}, {"den", {1.0, kA}}});
  d.connect("ref.y", "pi.r");
  d.connect("lag.y", "pi.y");
  d.connect("pi.u", "hold.u");
  d.connect("hold.y", "lag.u");
  const Model m(d);
  const LinearModel lm = linearize(m, {"ref.y"}, {"lag.y"}, options(), at_start(kTs));
  ASSERT_EQ(lm.states.size(), 2u);
  EXPECT_EQ(lm.states[1], "pi.xd[0]");  // the integral; the held output u is dropped
  const double e = std::exp(-kA * kTs), b = (1.0 - e) / kA;
  for (double w : {0.1, 3.0, 20.0}) {
    const cd z = std::exp(cd(0.0, w * kTs));
    const cd c = kp + ki * kTs / (z - 1.0), p = b / (z - e), closed = c * p / (1.0 + c * p);
    EXPECT_LT(std::abs(linear_response(lm, z) - closed), 1e-12 * std::abs(closed)) << "w = " << w;
  }
  // The loop opened at the controller's output: -C(z) P(z).
  LinearizeOptions how = at_start(kTs);
  how.open = {"pi.u"};
  const LinearModel loop = linearize(m, {"pi.u"}, {"pi.u"}, options(), how);
  const cd z = std::exp(cd(0.0, 2.0 * kTs)), cp = (kp + ki * kTs / (z - 1.0)) * b / (z - e);
  EXPECT_LT(std::abs(linear_response(loop, z) + cp), 1e-12 * std::abs(cp));
  // In continuous time the integral action still gives a DC gain of 1 (not B = 0).
  const LinearModel cont = linearize(m, {"ref.y"}, {"lag.y"}, options(), at_start());
  EXPECT_NEAR(std::abs(linear_response(cont, cd(1e-9, 0.0))), 1.0, 1e-7);
}

TEST(LinearizeSampled, ADiscreteLagConvertsToContinuousTimeByZohAndTustin) {
  const double b = 0.4, a = 0.6, T = 0.05;
  const Model m(discrete_lag(b, a, T));
  const LinearModel zoh = linearize(m, {"u.y"}, {"g.y"}, options(), at_start(0, "zoh"));
  ASSERT_EQ(zoh.states, std::vector<std::string>{"g.xd[1]"});  // x[k+1]; x[k] and u[k] dropped
  const double ac = std::log(a) / T;  // [ac bc; 0 0] = logm([a b; 0 1]) / T
  EXPECT_NEAR(zoh.A[0], ac, 1e-12);
  EXPECT_NEAR(zoh.B[0] * zoh.C[0], b * ac / (a - 1.0), 1e-12);
  const LinearModel tustin = linearize(m, {"u.y"}, {"g.y"}, options(), at_start(0, "tustin"));
  EXPECT_EQ(tustin.method, "tustin");
  for (double w : {0.5, 10.0, 100.0}) {  // z = (1 + sT/2) / (1 - sT/2)
    const cd s(0.0, w),
        want = b * (1.0 - s * T / 2.0) / ((1.0 + s * T / 2.0) - a * (1.0 - s * T / 2.0));
    EXPECT_LT(std::abs(linear_response(tustin, s) - want), 1e-12 * std::abs(want)) << "w = " << w;
  }
}

TEST(LinearizeSampled, BlocksAtOtherRatesAreResampled) {
  const double b = 0.4, a = 0.6, T = 0.05;
  // Twice as fast: two updates per sample with the input held, [a b; 0 1]^2.
  const LinearModel fast =
      linearize(Model(discrete_lag(b, a, T)), {"u.y"}, {"g.y"}, options(), at_start(2 * T));
  EXPECT_NEAR(fast.A[0], a * a, 1e-15);
  EXPECT_NEAR(fast.B[0] * fast.C[0], a * b + b, 1e-15);
  // Twice as slow: d2c then c2d, a^(1/2) and b (a^(1/2) - 1) / (a - 1).
  const LinearModel slow =
      linearize(Model(discrete_lag(b, a, T)), {"u.y"}, {"g.y"}, options(), at_start(T / 2));
  EXPECT_NEAR(slow.A[0], std::sqrt(a), 1e-13);
  EXPECT_NEAR(slow.B[0] * slow.C[0], b * (std::sqrt(a) - 1.0) / (a - 1.0), 1e-13);
}

TEST(LinearizeSampled, ADiscreteIntegratorKeepsOnlyWhatItsOutputShows) {
  // Forward Euler y[k+1] = y[k] + K T u[k]: its stored u[k-1] folds into the next output, a
  // pole at z = 0 the output never shows; the minimal model is K T / (z - 1), K / s by zoh.
  const double K = 2.5, T = 0.2;
  Diagram d;
  d.add("Constant", "u", {{"value", 1.0}});
  d.add("DiscreteIntegrator", "integ", {{"gain", K}, {"sample_time", T}});
  d.connect("u.y", "integ.u");
  const Model m(d);
  const LinearModel disc = linearize(m, {"u.y"}, {"integ.y"}, options(), at_start(T));
  ASSERT_EQ(disc.states, std::vector<std::string>{"integ.z[0]"});
  EXPECT_NEAR(disc.A[0], 1.0, 1e-12);
  EXPECT_NEAR(disc.B[0] * disc.C[0], K * T, 1e-10);
  const LinearModel cont = linearize(m, {"u.y"}, {"integ.y"}, options(), at_start());
  EXPECT_NEAR(cont.A[0], 0.0, 1e-10);
  EXPECT_NEAR(cont.B[0] * cont.C[0], K, 1e-9);
}

TEST(LinearizeSampled, ADiagramWithoutDiscreteBlocksIsDiscretisedWhole) {
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("TransferFunction", "lag", {{"num", {1.0}}, {"den", {1.0, kA}}});
  d.connect("u.y", "lag.u");
  const Model m(d);
  const LinearModel lm = linearize(m, {"u.y"}, {"lag.y"}, options(), at_start(kTs));
  const double e = std::exp(-kA * kTs);
  EXPECT_NEAR(lm.A[0], e, 1e-15);
  EXPECT_NEAR(lm.B[0] * lm.C[0], (1.0 - e) / kA, 1e-15);
  // Continuous: the old path, with no method to state.
  EXPECT_EQ(linearize(m, {"u.y"}, {"lag.y"}, options(), at_start()).method, "");
}

TEST(LinearizeSampled, ModesOfSwitchingBlocksAreHeldNotSampled) {
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("ZeroOrderHold", "hold", {{"sample_time", kTs}});
  d.add("Saturation", "sat", {{"lower", -1.0}, {"upper", 1.0}});
  d.add("TransferFunction", "lag", {{"num", {1.0}}, {"den", {1.0, kA}}});
  d.connect("u.y", "hold.u");
  d.connect("hold.y", "sat.u");
  d.connect("sat.y", "lag.u");
  const LinearModel lm = linearize(Model(d), {"u.y"}, {"lag.y"}, options(), at_start(kTs));
  ASSERT_EQ(lm.states, std::vector<std::string>{"lag"});
  EXPECT_NEAR(lm.B[0] * lm.C[0], (1.0 - std::exp(-kA * kTs)) / kA, 1e-15);
}

TEST(LinearizeSampled, WhatHasNoLinearisationIsRefusedNamingTheBlock) {
  {  // a unit delay (a pole at z = 0) has no continuous equivalent by zoh, one by tustin
    Diagram d;
    d.add("Constant", "u", {{"value", 0.0}});
    d.add("UnitDelay", "delay", {{"sample_time", kTs}});
    d.connect("u.y", "delay.u");
    const Model m(d);
    EXPECT_THROW_MSG(linearize(m, {"u.y"}, {"delay.y"}, options(), at_start()), DiagramError,
                     "block \"delay\" (type UnitDelay)", "pole at z = 0", "tustin");
    const LinearModel lm = linearize(m, {"u.y"}, {"delay.y"}, options(), at_start(0, "tustin"));
    const cd s(0.0, 7.0), want = (1.0 - s * kTs / 2.0) / (1.0 + s * kTs / 2.0);
    EXPECT_LT(std::abs(linear_response(lm, s) - want), 1e-12);
  }
  {  // a Memory holds the previous solver step's input
    Diagram d;
    d.add("Constant", "u", {{"value", 0.0}});
    d.add("Memory", "mem");
    d.connect("u.y", "mem.u");
    EXPECT_THROW_MSG(linearize(Model(d), {"u.y"}, {"mem.y"}, options(), at_start(kTs)),
                     DiagramError, "block \"mem\" (type Memory)", "UnitDelay");
  }
  {  // a Quantizer's slope is zero between its steps
    Diagram d;
    d.add("Constant", "u", {{"value", 0.3}});
    d.add("Quantizer", "q", {{"interval", 0.5}});
    d.connect("u.y", "q.u");
    EXPECT_THROW_MSG(linearize(Model(d), {"u.y"}, {"q.y"}, options(), at_start()), DiagramError,
                     "block \"q\" (type Quantizer) changes its output in steps", "Gain of 1");
  }
  {  // holds sampling at the same period but at different instants
    Diagram d = held_lag();
    d.add("ZeroOrderHold", "late", {{"sample_time", kTs}, {"offset", 0.03}});
    d.connect("lag.y", "late.u");
    EXPECT_THROW_MSG(linearize(Model(d), {"u.y"}, {"late.y"}, options(), at_start(kTs)),
                     DiagramError, "block \"late\" (type ZeroOrderHold) hits at offset 0.03",
                     "same offset");
  }
  {  // a pole on the negative real axis has no zoh equivalent
    EXPECT_THROW_MSG(
        linearize(Model(discrete_lag(1.0, -0.5, kTs)), {"u.y"}, {"g.y"}, options(), at_start()),
        DiagramError, "block \"g\" (type DiscreteTransferFunction)", "pole at z = -0.5");
  }
  const Model m(held_lag());
  EXPECT_THROW_MSG(linearize(m, {"u.y"}, {"lag.y"}, options(), at_start(-1.0)), ParamError,
                   "sample_time");
  EXPECT_THROW_MSG(linearize(m, {"u.y"}, {"lag.y"}, options(), at_start(kTs, "foh")), ParamError,
                   "must be zoh or tustin, got \"foh\"");
}

TEST(Discretize, ZohAndTustinAgainstClosedFormsAndRoundTrips) {
  using namespace blocksim::sim;
  StateSpaceMatrices lag{Eigen::MatrixXd::Constant(1, 1, -kA), Eigen::MatrixXd::Ones(1, 1),
                         Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1)};
  const double e = std::exp(-kA * kTs);
  EXPECT_NEAR(c2d(lag, kTs, Conversion::Zoh, "lag").A(0, 0), e, 1e-15);
  EXPECT_NEAR(c2d(lag, kTs, Conversion::Zoh, "lag").B(0, 0), (1 - e) / kA, 1e-15);
  const StateSpaceMatrices t = c2d(lag, kTs, Conversion::Tustin, "lag");
  EXPECT_NEAR(t.A(0, 0), (1 - kA * kTs / 2) / (1 + kA * kTs / 2), 1e-15);
  // A two-state oscillating model and back, both ways.
  StateSpaceMatrices osc;
  osc.A.resize(2, 2);
  osc.A << -0.5, 4.0, -4.0, -0.5;
  osc.B.resize(2, 1);
  osc.B << 1.0, 0.5;
  osc.C.resize(1, 2);
  osc.C << 1.0, -2.0;
  osc.D = Eigen::MatrixXd::Constant(1, 1, 0.3);
  for (Conversion how : {Conversion::Zoh, Conversion::Tustin}) {
    const StateSpaceMatrices back = d2c(c2d(osc, kTs, how, "osc"), kTs, how, "osc");
    EXPECT_LT((back.A - osc.A).norm(), 1e-12) << conversion_name(how);
    EXPECT_LT((back.B - osc.B).norm(), 1e-12) << conversion_name(how);
    EXPECT_LT((back.C - osc.C).norm(), 1e-12) << conversion_name(how);
    EXPECT_LT((back.D - osc.D).norm(), 1e-12) << conversion_name(how);
  }
  // Resampling by an integer ratio is the same as d2c then c2d where the logarithm exists.
  const StateSpaceMatrices d = c2d(osc, kTs, Conversion::Zoh, "osc");
  const StateSpaceMatrices power = resample(d, kTs, 3 * kTs, Conversion::Zoh, "osc");
  const StateSpaceMatrices direct = c2d(osc, 3 * kTs, Conversion::Zoh, "osc");
  EXPECT_LT((power.A - direct.A).norm(), 1e-13);
  EXPECT_LT((power.B - direct.B).norm(), 1e-13);
}

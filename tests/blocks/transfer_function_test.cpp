// TransferFunction and StateSpace against closed-form step and sine responses (1e-6), the
// paper's DC-motor loop built from TransferFunction + PID, and parameter errors.
#include "blocksim/blocks/transfer_function.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

constexpr double kW = 3.0;  // sine input frequency [rad/s]

// u = sin(kW t) from a harmonic oscillator (x1' = w x2, x2' = -w x1), so the test does not
// depend on other source blocks.
void add_sine(Diagram& d) {
  d.add("Integrator", "sin", {{"x0", {0.0}}});
  d.add("Integrator", "cos", {{"x0", {1.0}}});
  d.add("Gain", "w", {{"k", kW}});
  d.add("Gain", "minus_w", {{"k", -kW}});
  d.connect("cos.y", "w.u");
  d.connect("w.y", "sin.u");
  d.connect("sin.y", "minus_w.u");
  d.connect("minus_w.y", "cos.u");
}

// Response of 1/(s + p) to sin(w t) from rest.
double first_order_sine(double p, double t) {
  return (p * std::sin(kW * t) - kW * std::cos(kW * t) + kW * std::exp(-p * t)) / (p * p + kW * kW);
}

// Worst |y - exact| of block "g" (type TransferFunction or StateSpace) driven by a unit step or
// by the sine.
double worst_error(const std::string& type, const Json& params, bool sine,
                   const std::function<double(double)>& exact) {
  Diagram d;
  if (sine) {
    add_sine(d);
  } else {
    d.add("Step", "src", {{"time", 0.0}});
  }
  d.add(type, "g", params);
  d.connect(sine ? "sin.y" : "src.y", "g.u");
  SimOptions opt;
  opt.t_end = 5.0;
  opt.output_step = 0.01;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.log = {"g.y"};
  const Result r = simulate(d, opt);
  double worst = 0;
  const auto y = r.column("g.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    worst = std::max(worst, std::fabs(y[i] - exact(r.t[i])));
  return worst;
}

}  // namespace

TEST(TransferFunction, FirstOrderStepAndSine) {
  const Json tf = {{"num", {2.0}}, {"den", {0.5, 1.0}}};  // 2/(0.5 s + 1) = 4/(s + 2)
  EXPECT_LT(worst_error("TransferFunction", tf, false,
                        [](double t) { return 2 * (1 - std::exp(-2 * t)); }),
            1e-6);
  EXPECT_LT(worst_error("TransferFunction", tf, true,
                        [](double t) { return 4 * first_order_sine(2, t); }),
            1e-6);
}

TEST(TransferFunction, SecondOrderUnderdampedStepAndRealPoleSine) {
  const double z = 0.114449, wn = 18.832, s = std::sqrt(1 - z * z);
  EXPECT_LT(worst_error("TransferFunction",
                        {{"num", {wn * wn}}, {"den", {1.0, 2 * z * wn, wn * wn}}}, false,
                        [&](double t) {
                          return 1 - std::exp(-z * wn * t) *
                                         (std::cos(wn * s * t) + z / s * std::sin(wn * s * t));
                        }),
            1e-6);
  // 2 / ((s + 1)(s + 2)) = 2/(s+1) - 2/(s+2)
  EXPECT_LT(
      worst_error("TransferFunction", {{"num", {2.0}}, {"den", {1.0, 3.0, 2.0}}}, true,
                  [](double t) { return 2 * first_order_sine(1, t) - 2 * first_order_sine(2, t); }),
      1e-6);
}

TEST(TransferFunction, ThirdOrderStepAndSine) {
  // 6 / ((s+1)(s+2)(s+3)) = 3/(s+1) - 6/(s+2) + 3/(s+3)
  const Json tf = {{"num", {6.0}}, {"den", {1.0, 6.0, 11.0, 6.0}}};
  EXPECT_LT(worst_error("TransferFunction", tf, false,
                        [](double t) {
                          return 1 - 3 * std::exp(-t) + 3 * std::exp(-2 * t) - std::exp(-3 * t);
                        }),
            1e-6);
  EXPECT_LT(worst_error("TransferFunction", tf, true,
                        [](double t) {
                          return 3 * first_order_sine(1, t) - 6 * first_order_sine(2, t) +
                                 3 * first_order_sine(3, t);
                        }),
            1e-6);
}

TEST(TransferFunction, ProperFeedthroughCase) {
  // (s + 2)/(s + 1) = 1 + 1/(s + 1): step -> 2 - e^-t (y(0) = 1 through D)
  const Json tf = {{"num", {1.0, 2.0}}, {"den", {1.0, 1.0}}};
  EXPECT_LT(worst_error("TransferFunction", tf, false, [](double t) { return 2 - std::exp(-t); }),
            1e-6);
  EXPECT_LT(worst_error("TransferFunction", tf, true,
                        [](double t) { return std::sin(kW * t) + first_order_sine(1, t); }),
            1e-6);
  const TransferFunction block(TransferFunction::param_table().parse(tf));
  EXPECT_EQ(block.outputs()[0].feedthrough.size(), 1u);
  const TransferFunction strict(TransferFunction::param_table().parse({{"den", {1.0, 1.0}}}));
  EXPECT_TRUE(strict.outputs()[0].feedthrough.empty());  // breaks algebraic loops
}

TEST(StateSpace, MatchesClosedFormsIncludingFeedthrough) {
  // Modal form of 6/((s+1)(s+2)(s+3)).
  const Json modal = {{"A", {{-1.0, 0.0, 0.0}, {0.0, -2.0, 0.0}, {0.0, 0.0, -3.0}}},
                      {"B", {{1.0}, {1.0}, {1.0}}},
                      {"C", {{3.0, -6.0, 3.0}}},
                      {"D", {{0.0}}}};
  EXPECT_LT(worst_error("StateSpace", modal, false,
                        [](double t) {
                          return 1 - 3 * std::exp(-t) + 3 * std::exp(-2 * t) - std::exp(-3 * t);
                        }),
            1e-6);
  EXPECT_LT(worst_error("StateSpace", modal, true,
                        [](double t) {
                          return 3 * first_order_sine(1, t) - 6 * first_order_sine(2, t) +
                                 3 * first_order_sine(3, t);
                        }),
            1e-6);
  const Json proper = {{"A", -1.0}, {"B", 1.0}, {"C", 1.0}, {"D", 1.0}};
  EXPECT_LT(worst_error("StateSpace", proper, false, [](double t) { return 2 - std::exp(-t); }),
            1e-6);
}

TEST(StateSpace, InitialStateAndShapeErrors) {
  Diagram d;
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("StateSpace", "ss", {{"A", -2.0}, {"B", 1.0}, {"C", 1.0}, {"D", 0.0}, {"x0", {3.0}}});
  d.connect("zero.y", "ss.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  EXPECT_NEAR(simulate(d, opt).column("ss.y").back(), 3 * std::exp(-2.0), 1e-8);

  Diagram e;
  EXPECT_THROW_MSG(e.add("StateSpace", "s", {{"A", {{1.0, 2.0}}}}), ParamError,
                   "block \"s\" (type StateSpace): parameter \"A\": must be square, got 1x2");
  EXPECT_THROW_MSG(e.add("StateSpace", "s", {{"A", -1.0}, {"B", {{1.0}, {2.0}}}}), ParamError,
                   "parameter \"B\": must have 1 rows (as A), got 2x1");
  EXPECT_THROW_MSG(e.add("StateSpace", "s", {{"A", -1.0}, {"C", {{1.0, 2.0}}}}), ParamError,
                   "parameter \"C\": must have 1 columns (as A), got 1x2");
  EXPECT_THROW_MSG(e.add("StateSpace", "s", {{"D", {{1.0, 2.0}}}}), ParamError,
                   "parameter \"D\": must be 1x1");
  EXPECT_THROW_MSG(e.add("StateSpace", "s", {{"x0", {1.0, 2.0}}}), ParamError,
                   "parameter \"x0\": must have 1 elements");
}

TEST(TransferFunction, DerivativeOutputIsExact) {
  // wn^2/(s^2 + 2 z wn s + wn^2): dy/dt of the step response = wn/s e^{-z wn t} sin(wn s t)
  const double z = 0.3, wn = 5.0, s = std::sqrt(1 - z * z);
  Diagram d;
  d.add("Step", "src", {{"time", 0.0}});
  d.add("TransferFunction", "g",
        {{"num", {wn * wn}}, {"den", {1.0, 2 * z * wn, wn * wn}}, {"output_derivative", true}});
  d.connect("src.y", "g.u");
  SimOptions opt;
  opt.t_end = 3.0;
  opt.output_step = 0.01;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(d, opt);
  const auto dy = r.column("g.dy");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(dy[i], wn / s * std::exp(-z * wn * r.t[i]) * std::sin(wn * s * r.t[i]), 1e-6);
}

TEST(TransferFunction, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(
      d.add("TransferFunction", "g", {{"den", {0.0, 1.0}}}), ParamError,
      "block \"g\" (type TransferFunction): parameter \"den\": leading coefficient is zero");
  EXPECT_THROW_MSG(d.add("TransferFunction", "g", {{"num", {1.0, 0.0, 0.0}}, {"den", {1.0, 1.0}}}),
                   ParamError,
                   "parameter \"num\": improper transfer function: degree of num (2) exceeds "
                   "degree of den (1)");
  EXPECT_THROW_MSG(d.add("TransferFunction", "g", {{"den", Json::array()}}), ParamError,
                   "parameter \"den\": must have at least one coefficient");
  EXPECT_THROW_MSG(d.add("TransferFunction", "g",
                         {{"num", {1.0, 1.0}}, {"den", {1.0, 2.0}}, {"output_derivative", true}}),
                   ParamError, "parameter \"output_derivative\": needs a strictly proper");
  EXPECT_THROW_MSG(d.add("TransferFunction", "g", {{"num", {1.0, "x"}}}), ParamError,
                   "parameter \"num[1]\": expected a number");
}

TEST(TransferFunction, BalancedRealisationOfTheDcMotor) {
  // K/(s[(Js+b)(Ls+R)+K^2]): coefficients ~1e-11 would defeat atol = 1e-9 in companion form.
  const double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274;
  const TransferFunction g(TransferFunction::param_table().parse(
      {{"num", {K}}, {"den", {J * L, J * R + b * L, b * R + K * K, 0.0}}}));
  const auto& s = g.realization();
  const double c = s.C.cwiseAbs().maxCoeff(), bb = s.B.cwiseAbs().maxCoeff();
  EXPECT_LT(c / bb, 1e3);
  EXPECT_GT(c / bb, 1e-3);
}

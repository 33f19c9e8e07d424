// Derivative: the filtered derivative of a sine and of a ramp against the closed-form solutions
// of x' = (u - x) / tau with x(t0) = u(t0); y = 0 for a constant input; parameter errors.
#include "blocksim/blocks/derivative.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Derivative, FilteredDerivativeOfASine) {
  // u = sin t, x(0) = 0: x = (sin t - tau cos t + tau e^{-t/tau}) / (1 + tau^2), y = (u - x)/tau,
  // which tends to (cos t + tau sin t) / (1 + tau^2), i.e. du/dt for small tau.
  const double tau = 0.1;
  Diagram d;
  d.add("Sine", "u");
  d.add("Derivative", "der", {{"tau", tau}});
  d.connect("u.y", "der.u");
  const Result r = simulate(d, tight_options(5.0, 0.01));
  const auto y = r.column("der.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double x = (std::sin(t) - tau * std::cos(t) + tau * std::exp(-t / tau)) / (1 + tau * tau);
    EXPECT_NEAR(y[i], (std::sin(t) - x) / tau, 1e-7) << "t = " << t;
  }
  EXPECT_EQ(y[0], 0.0);
}

TEST(Derivative, FilteredDerivativeOfARamp) {
  // u = 2 (t - 1) from t = 1: y = 2 (1 - e^{-(t - 1)/tau}), and 0 before.
  const double tau = 0.05;
  Diagram d;
  d.add("Ramp", "u", {{"slope", 2.0}, {"start_time", 1.0}});
  d.add("Derivative", "der", {{"tau", tau}});
  d.connect("u.y", "der.u");
  const Result r = simulate(d, tight_options(2.0, 0.01));
  const auto y = r.column("der.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(y[i], t < 1.0 ? 0.0 : 2.0 * (1.0 - std::exp(-(t - 1.0) / tau)), 1e-7)
        << "t = " << t;
  }
}

TEST(Derivative, ConstantInputGivesZeroFromTheStart) {
  Diagram d;
  d.add("Constant", "c", {{"value", {5.0, -3.0}}});
  d.add("Derivative", "der", {{"width", 2}});
  d.connect("c.y", "der.u");
  const Result r = simulate(d, tight_options(1.0, 0.25));
  for (double y : r.get("der.y").data) EXPECT_EQ(y, 0.0);
}

TEST(Derivative, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Derivative", "der", {{"tau", 0.0}}), ParamError,
                   "block \"der\" (type Derivative)", "parameter \"tau\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("Derivative", "der", {{"width", 0}}), ParamError,
                   "parameter \"width\": must be in [1, 1e6], got 0");
  Derivative::Params p;
  p.tau = -1.0;
  EXPECT_THROW_MSG(Derivative{p}, ParamError, "parameter \"tau\": must be > 0, got -1");
  p.tau = 0.1;
  p.width = 0;
  EXPECT_THROW_MSG(Derivative{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got 0");
}

// OutputPredictor: with an exact model the Smith prediction equals the delay-free response.
#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(OutputPredictor, ExactModelPredictsTheDelayFreeResponse) {
  const double wn = 4.0, z = 0.3, td = 0.2, s = std::sqrt(1 - z * z);
  Diagram d;
  d.add("Step", "u", {{"time", 0.0}});
  d.add("TransferFunction", "plant",
        {{"num", {wn * wn}}, {"den", {1.0, 2 * z * wn, wn * wn}}, {"output_derivative", true}});
  d.add("TransportDelay", "delay", {{"delay", td}, {"width", 1}});
  d.add("TransportDelay", "delay_dot", {{"delay", td}});
  d.add("OutputPredictor", "pred", {{"wn", wn}, {"zeta", z}, {"delay", td}});
  d.connect("u.y", "plant.u");
  d.connect("plant.y", "delay.u");  // measured y(t) = plant(t - td)
  d.connect("plant.dy", "delay_dot.u");
  d.connect("delay.y", "pred.y");
  d.connect("delay_dot.y", "pred.y_dot");
  d.connect("u.y", "pred.u");
  SimOptions opt;
  opt.t_end = 3.0;
  opt.output_step = 0.01;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(d, opt);
  double worst = 0, worst_d = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double y =
        1 - std::exp(-z * wn * t) * (std::cos(wn * s * t) + z / s * std::sin(wn * s * t));
    const double yd = wn / s * std::exp(-z * wn * t) * std::sin(wn * s * t);
    worst = std::max(worst, std::fabs(r.column("pred.y_pred")[i] - y));
    worst_d = std::max(worst_d, std::fabs(r.column("pred.yd_pred")[i] - yd));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_LT(worst_d, 1e-5);
}

TEST(OutputPredictor, WithoutMeasuredDerivativeUsesTheModel) {
  Diagram d;
  d.add("Step", "u", {{"time", 0.0}});
  d.add("Constant", "y", {{"value", {0.0}}});
  d.add("OutputPredictor", "pred", {{"wn", 2.0}, {"zeta", 0.5}, {"delay", 0.1}});
  d.connect("u.y", "pred.u");
  d.connect("y.y", "pred.y");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.1;
  const Result r = simulate(d, opt);
  EXPECT_GT(r.column("pred.yd_pred").back(), 0.0);  // y_m'(t) of the rising model
}

TEST(OutputPredictor, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("OutputPredictor", "p", {{"wn", 0.0}}), ParamError,
                   "block \"p\" (type OutputPredictor): parameter \"wn\": must be > 0");
  EXPECT_THROW_MSG(d.add("OutputPredictor", "p", {{"delay", -1.0}}), ParamError,
                   "parameter \"delay\": must be >= 0");
}

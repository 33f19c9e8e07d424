// TransportDelay and DelayLine: delayed step edges exact, delayed sine to 1e-6, a closed loop
// with a 0.2 s delay against the method-of-steps solution, bounded history, errors.
#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/blocks/delay_line.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(TransportDelay, DelayedStepEdgeLandsExactly) {
  Diagram d;
  d.add("Step", "s", {{"time", 0.5}, {"initial", -1.0}, {"final", 2.0}});
  d.add("TransportDelay", "delay", {{"delay", 0.2}, {"initial", 7.0}});
  d.connect("s.y", "delay.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.01;
  opt.log_events = true;
  const Result r = simulate(d, opt);
  const auto y = r.column("delay.y");
  bool edge = false;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    if (t < 0.2 - 1e-12) {
      EXPECT_EQ(y[i], 7.0) << "t = " << t;
    }  // initial output
    if (t > 0.2 + 1e-12 && t < 0.7 - 1e-12) {
      EXPECT_EQ(y[i], -1.0) << t;
    }  // u(t - 0.2)
    if (t > 0.7 + 1e-12) {
      EXPECT_EQ(y[i], 2.0) << "t = " << t;
    }
    if (t == 0.7 && i + 1 < r.t.size() && r.t[i + 1] == 0.7)
      edge = edge || (y[i] == -1.0 && y[i + 1] == 2.0);
  }
  EXPECT_TRUE(edge) << "no exact edge at t = 0.7 (rows before and after the event)";
  int at_07 = 0;
  for (const auto& ev : r.events) at_07 += ev.block == "delay" && ev.t == 0.5 + 0.2;
  EXPECT_EQ(at_07, 1);
}

TEST(TransportDelay, DelayedSineMatchesShiftedInput) {
  const double w = 2.0, td = 0.3;
  Diagram d;  // sin(w t) from a harmonic oscillator
  d.add("Integrator", "sin", {{"x0", {0.0}}});
  d.add("Integrator", "cos", {{"x0", {1.0}}});
  d.add("Gain", "w", {{"k", w}});
  d.add("Gain", "mw", {{"k", -w}});
  d.connect("cos.y", "w.u");
  d.connect("w.y", "sin.u");
  d.connect("sin.y", "mw.u");
  d.connect("mw.y", "cos.u");
  d.add("TransportDelay", "delay", {{"delay", td}});
  d.connect("sin.y", "delay.u");
  SimOptions opt;
  opt.t_end = 10.0;
  opt.output_step = 0.01;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(d, opt);
  double worst = 0;
  const auto y = r.column("delay.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    worst = std::max(worst, std::fabs(y[i] - (t < td ? 0.0 : std::sin(w * (t - td)))));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(TransportDelay, ClosedLoopMatchesMethodOfSteps) {
  // x' = -k x(t - tau), x = 1 for t <= 0:
  //   x(t) = sum_{j=0}^{n} (-k)^j (t - (j-1) tau)^j / j!   on [(n-1) tau, n tau]
  const double k = 2.0, tau = 0.2;
  Diagram d;
  d.add("Integrator", "x", {{"x0", {1.0}}});
  d.add("TransportDelay", "delay", {{"delay", tau}, {"initial", 1.0}});
  d.add("Gain", "k", {{"k", -k}});
  d.connect("x.y", "delay.u");
  d.connect("delay.y", "k.u");
  d.connect("k.y", "x.u");
  SimOptions opt;
  opt.t_end = 3.0;
  opt.output_step = 0.01;
  opt.rtol = 1e-9;
  opt.atol = 1e-11;
  const Result r = simulate(d, opt);
  double worst = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const int n = static_cast<int>(std::floor(t / tau + 1e-12)) + 1;
    double exact = 0, fact = 1;
    for (int j = 0; j <= n; ++j) {
      if (j > 0) fact *= j;
      const double base = t - (j - 1) * tau;
      if (base < 0) break;
      exact += std::pow(-k, j) * std::pow(base, j) / fact;
    }
    worst = std::max(worst, std::fabs(r.column("x.y")[i] - exact));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(TransportDelay, ZeroDelayFeedsThroughAndFormsAlgebraicLoops) {
  Diagram d;
  d.add("Constant", "c");
  d.add("Sum", "s");
  d.add("TransportDelay", "delay", {{"delay", 0.0}});
  d.connect("c.y", "s.u1");
  d.connect("s.y", "delay.u");
  d.connect("delay.y", "s.u2");
  EXPECT_THROW_MSG(Model m(d), DiagramError, "algebraic loop", "delay.y -> s.u2");
  Diagram e;
  e.add("Constant", "c");
  e.add("Sum", "s");
  e.add("TransportDelay", "delay", {{"delay", 0.1}});
  e.connect("c.y", "s.u1");
  e.connect("s.y", "delay.u");
  e.connect("delay.y", "s.u2");
  EXPECT_NO_THROW(Model m(e));
}

TEST(TransportDelay, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(
      d.add("TransportDelay", "delay", {{"delay", -0.2}}), ParamError,
      "block \"delay\" (type TransportDelay): parameter \"delay\": must be >= 0, got -0.2");
  EXPECT_THROW_MSG(d.add("TransportDelay", "delay", {{"interpolation", "spline"}}), ParamError,
                   "parameter \"interpolation\": must be one of cubic, linear");
}

TEST(DelayLine, CubicWithExactSlopesIsExactForCubics) {
  DelayLine line(1);
  auto f = [](double t) { return 1 + t - 2 * t * t + 0.5 * t * t * t; };
  auto df = [](double t) { return 1 - 4 * t + 1.5 * t * t; };
  for (double t : {0.0, 0.3, 0.5, 1.1, 2.0}) {
    const double v = f(t), s = df(t);
    line.push(t, &v, &s);
  }
  for (double t = 0; t <= 2.0; t += 0.05) {
    double y;
    line.value(t, true, &y);
    EXPECT_NEAR(y, f(t), 1e-13) << "t = " << t;
  }
}

TEST(DelayLine, EstimatedSlopesAreExactForQuadraticsAndJumpsAreRightContinuous) {
  DelayLine line(1);
  auto f = [](double t) { return 3 - t + 0.7 * t * t; };
  for (double t : {0.0, 0.2, 0.5, 0.6, 1.0}) {
    const double v = f(t);
    line.push(t, &v);
  }
  const double jump = 11.0;  // then 10 + t
  line.push(1.0, &jump);     // a jump at t = 1
  for (double t : {1.5, 2.0}) {
    const double v = 10 + t;
    line.push(t, &v);
  }
  double y;
  for (double t = 0; t < 1.0; t += 0.05) {
    line.value(t, true, &y);
    EXPECT_NEAR(y, f(t), 1e-12) << "t = " << t;
  }
  line.value(1.0, true, &y);
  EXPECT_EQ(y, jump);  // right-continuous
  line.left_value(1.0, &y);
  EXPECT_NEAR(y, f(1.0), 1e-15);
  line.value(1.75, true, &y);
  EXPECT_NEAR(y, 11.75, 1e-12);  // linear after the jump, slopes from that side only
}

TEST(DelayLine, PruningKeepsTheHistoryBounded) {
  DelayLine line(2);
  const double v[2] = {1.0, 2.0};
  for (int k = 0; k < 200000; ++k) {
    line.push(k * 1e-3, v);
    line.prune(k * 1e-3 - 0.2);
  }
  EXPECT_LE(line.size(), 204u);  // 0.2 s of 1 ms points plus the two interpolation needs
}

// A second-order system built from blocks against the closed-form step response.
//   G(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2):  y'' = wn^2 (u - y) - 2 zeta wn y'
// Peak time t_p = pi / (wn sqrt(1 - zeta^2)), overshoot M_p = exp(-zeta pi / sqrt(1 - zeta^2)).
#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"

using namespace blocksim;

namespace {

constexpr double kZeta = 0.114449, kWn = 188.32;

Diagram second_order() {
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.add("Gain", "wn2", {{"k", kWn * kWn}});
  d.add("Gain", "damp", {{"k", 2 * kZeta * kWn}});
  d.add("Sum", "acc", {{"signs", "+-"}});
  d.add("Integrator", "ydot");
  d.add("Integrator", "y");
  d.add("HitCrossing", "peak", {{"direction", "falling"}});
  d.connect("ref.y", "err.u1");
  d.connect("y.y", "err.u2");
  d.connect("err.y", "wn2.u");
  d.connect("wn2.y", "acc.u1");
  d.connect("ydot.y", "damp.u");
  d.connect("damp.y", "acc.u2");
  d.connect("acc.y", "ydot.u");
  d.connect("ydot.y", "y.u");
  d.connect("ydot.y", "peak.u");
  return d;
}

}  // namespace

TEST(SecondOrder, OvershootAndPeakTimeMatchClosedForm) {
  SimOptions opt;
  opt.t_end = 0.03;  // past the first peak, before the second
  opt.rtol = 1e-11;
  opt.atol = 1e-13;
  opt.log_events = true;
  opt.log = {"y.y"};
  const Result r = simulate(second_order(), opt);

  ASSERT_EQ(r.events.size(), 1u);  // one falling zero of y' in [0, 0.03]: the first peak
  const double tp = r.events[0].t;
  const double s = std::sqrt(1 - kZeta * kZeta);
  const double tp_exact = M_PI / (kWn * s);
  const double mp_exact = std::exp(-kZeta * M_PI / s);
  EXPECT_NEAR(tp / tp_exact, 1.0, 1e-6);

  // The row logged at the event holds y(t_p).
  double y_peak = NAN;
  const auto y = r.column("y.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] == tp) y_peak = y[i];
  ASSERT_FALSE(std::isnan(y_peak));
  EXPECT_NEAR((y_peak - 1.0) / mp_exact, 1.0, 1e-6);
  EXPECT_EQ(r.stats.zero_crossings, 1);
}

TEST(SecondOrder, WholeResponseMatchesClosedForm) {
  SimOptions opt;
  opt.t_end = 0.1;
  opt.output_step = 1e-4;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(second_order(), opt);
  ASSERT_EQ(r.t.size(), 1001u);
  const double s = std::sqrt(1 - kZeta * kZeta), wd = kWn * s;
  const auto y = r.column("y.y");
  double worst = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double exact =
        1 - std::exp(-kZeta * kWn * t) * (std::cos(wd * t) + kZeta / s * std::sin(wd * t));
    worst = std::max(worst, std::fabs(y[i] - exact));
  }
  EXPECT_LT(worst, 1e-7);
}

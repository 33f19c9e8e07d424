// StepInfo against closed forms:
// - the second-order system y'' + 2 zeta wn y' + wn^2 y = wn^2 u (zeta = 0.114449, wn = 188.32,
//   the paper's DC-motor loop model): overshoot exp(-zeta pi / sqrt(1 - zeta^2)), peak time
//   pi / (wn sqrt(1 - zeta^2)), and rise and settling times found independently here by
//   bisection on the closed-form response;
// - the first-order lag tau y' = u - y: no overshoot, rise time ln(9) tau, settling times
//   ln(50) tau (2 %) and ln(20) tau (5 %), for a rising and a falling step;
// plus the conventions (not reached / not settled, jumps at the step, u inside the band from
// the start) and parameter errors.
#include "blocksim/blocks/step_info.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

constexpr double kZeta = 0.114449, kWn = 188.32;

// Closed-form unit step response of the second-order system, tau = time since the step.
double h2(double tau) {
  if (tau <= 0) return 0.0;
  const double b = std::sqrt(1 - kZeta * kZeta), wd = kWn * b;
  return 1 - std::exp(-kZeta * kWn * tau) * (std::cos(wd * tau) + kZeta / b * std::sin(wd * tau));
}

// A root of f in [a, b] (f(a), f(b) of opposite signs) by bisection to the last bit.
double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && b - a > 0; ++i) {
    const double m = 0.5 * (a + b);
    if (m <= a || m >= b) break;
    const double fm = f(m);
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// The last time |h2 - 1| = band: scanned back from where the envelope exp(-zeta wn tau) / b
// falls below the band, then bisected.
double settling2(double band) {
  const double b = std::sqrt(1 - kZeta * kZeta);
  const double t_env = std::log(1 / (band * b)) / (kZeta * kWn);
  const double dt = 2 * M_PI / (kWn * b) / 4000;
  auto f = [band](double tau) { return std::fabs(h2(tau) - 1) - band; };
  double tau = t_env;
  while (f(tau) <= 0) tau -= dt;
  return bisect(f, tau, tau + dt);
}

// Step (initial -> final at t_step) into the second-order plant, whose state starts at
// `initial`; StepInfo "si" on y, with y' connected when `with_derivative`.
Diagram second_order(double t_step, double initial, double final, bool with_derivative) {
  Diagram d;
  d.add("Step", "ref", {{"time", t_step}, {"initial", initial}, {"final", final}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.add("Gain", "wn2", {{"k", kWn * kWn}});
  d.add("Gain", "damp", {{"k", 2 * kZeta * kWn}});
  d.add("Sum", "acc", {{"signs", "+-"}});
  d.add("Integrator", "ydot");
  d.add("Integrator", "y", {{"x0", {initial}}});
  d.add("StepInfo", "si", {{"final", final}, {"initial", initial}, {"t_step", t_step}});
  d.connect("ref.y", "err.u1");
  d.connect("y.y", "err.u2");
  d.connect("err.y", "wn2.u");
  d.connect("wn2.y", "acc.u1");
  d.connect("ydot.y", "damp.u");
  d.connect("damp.y", "acc.u2");
  d.connect("acc.y", "ydot.u");
  d.connect("ydot.y", "y.u");
  d.connect("y.y", "si.u");
  if (with_derivative) d.connect("ydot.y", "si.u_dot");
  return d;
}

// tau y' = u - y: Step -> Sum -> Gain 1/tau -> Integrator; y' is the gain's output.
Diagram first_order(double tau, double t_step, double final, bool with_derivative,
                    const Json& extra = Json::object()) {
  Diagram d;
  d.add("Step", "ref", {{"time", t_step}, {"final", final}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.add("Gain", "k", {{"k", 1 / tau}});
  d.add("Integrator", "y");
  Json p = {{"final", final}, {"t_step", t_step}};
  p.update(extra);
  d.add("StepInfo", "si", p);
  d.connect("ref.y", "err.u1");
  d.connect("y.y", "err.u2");
  d.connect("err.y", "k.u");
  d.connect("k.y", "y.u");
  d.connect("y.y", "si.u");
  if (with_derivative) d.connect("k.y", "si.u_dot");
  return d;
}

SimOptions tight_100_samples(double t_end) { return tight_options(t_end, t_end / 100); }

double last(const Result& r, const std::string& port) { return r.column("si." + port).back(); }

}  // namespace

TEST(StepInfo, SecondOrderMatchesClosedForm) {
  // A step 0.5 -> 2.5 at t = 0.01: metrics are relative to the step size 2, times from t_step.
  const double t_step = 0.01, y0 = 0.5, y1 = 2.5, a = y1 - y0, t_end = 0.3;
  const Result r = simulate(second_order(t_step, y0, y1, true), tight_100_samples(t_end));

  const double b = std::sqrt(1 - kZeta * kZeta);
  const double mp = std::exp(-kZeta * M_PI / b), tp = M_PI / (kWn * b);
  const double t10 = bisect([](double t) { return h2(t) - 0.1; }, 0, tp);
  const double t90 = bisect([](double t) { return h2(t) - 0.9; }, 0, tp);
  EXPECT_NEAR(last(r, "overshoot") / mp, 1.0, 1e-6);
  EXPECT_NEAR((last(r, "peak") - y0) / a, 1.0 + mp, 1e-6 * mp);
  EXPECT_NEAR(last(r, "t_peak") / tp, 1.0, 1e-6);
  EXPECT_NEAR(last(r, "rise_time") / (t90 - t10), 1.0, 1e-6);
  EXPECT_NEAR(last(r, "settling_2") / settling2(0.02), 1.0, 1e-6);
  EXPECT_NEAR(last(r, "settling_5") / settling2(0.05), 1.0, 1e-6);
  EXPECT_EQ(last(r, "undershoot"), 0.0);
  EXPECT_NEAR(last(r, "steady_error"), a * (1 - h2(t_end - t_step)), 1e-8);

  // Running values: before the step nothing is measured; at the first peak the overshoot is
  // already final; before the 90 % crossing the rise time is -1 (not reached).
  EXPECT_EQ(r.at("si.overshoot", 0.0), 0.0);
  EXPECT_EQ(r.at("si.rise_time", 0.0), 0.0);  // before t_step every output but peak is 0
  EXPECT_EQ(r.at("si.peak", 0.0), y0);
}

TEST(StepInfo, RunningValuesBeforeTheMetricsAreReached) {
  const double b = std::sqrt(1 - kZeta * kZeta), tp = M_PI / (kWn * b);
  const SimOptions o =
      tight_100_samples(0.3 * tp);  // after the 10 % crossing, before 90 % (h2 = 0.39)
  const Result r = simulate(second_order(0.0, 0.0, 1.0, true), o);
  EXPECT_EQ(last(r, "rise_time"), -1.0);
  EXPECT_NEAR(last(r, "settling_2"), o.t_end, 1e-15);  // outside the band: t - t_step
  EXPECT_NEAR(last(r, "peak"), h2(o.t_end), 1e-8);     // still rising: the present value
  EXPECT_NEAR(last(r, "t_peak"), o.t_end, 1e-15);
  EXPECT_EQ(last(r, "overshoot"), 0.0);
}

TEST(StepInfo, PeakFromSamplesWithoutDerivative) {
  // u_dot unconnected: the largest value at accepted steps, never above the true peak (beyond
  // solver error) and within 1e-3 of it here.
  const Result r = simulate(second_order(0.0, 0.0, 1.0, false), tight_100_samples(0.3));
  const double b = std::sqrt(1 - kZeta * kZeta);
  const double mp = std::exp(-kZeta * M_PI / b), tp = M_PI / (kWn * b);
  EXPECT_LE(last(r, "overshoot"), mp * (1 + 1e-8));
  EXPECT_NEAR(last(r, "overshoot") / mp, 1.0, 1e-3);
  EXPECT_NEAR(last(r, "t_peak") / tp, 1.0, 1e-3);
  // Level crossings are still located by the root finder.
  EXPECT_NEAR(last(r, "settling_2") / settling2(0.02), 1.0, 1e-6);
}

TEST(StepInfo, FirstOrderRisingAndFalling) {
  const double tau = 0.1, t_step = 0.5, t_end = 2.0;
  for (bool with_derivative : {true, false})
    for (double final : {2.0, -3.0}) {
      SCOPED_TRACE(testing::Message() << "final " << final << " u_dot " << with_derivative);
      const Result r =
          simulate(first_order(tau, t_step, final, with_derivative), tight_100_samples(t_end));
      const double y_end = final * (1 - std::exp(-(t_end - t_step) / tau));
      EXPECT_EQ(last(r, "overshoot"), 0.0);
      EXPECT_EQ(last(r, "undershoot"), 0.0);
      EXPECT_NEAR(last(r, "rise_time") / (std::log(9.0) * tau), 1.0, 1e-7);
      EXPECT_NEAR(last(r, "settling_2") / (std::log(50.0) * tau), 1.0, 1e-7);
      EXPECT_NEAR(last(r, "settling_5") / (std::log(20.0) * tau), 1.0, 1e-7);
      // Monotone: the peak is the present (last) value.
      EXPECT_NEAR(last(r, "peak"), y_end, 1e-8 * std::fabs(final));
      EXPECT_NEAR(last(r, "t_peak"), t_end - t_step, 1e-12);
      EXPECT_NEAR(last(r, "steady_error"), final - y_end, 1e-8 * std::fabs(final));
    }
}

TEST(StepInfo, NotSettledAndNotRisen) {
  // Stopped at t_step + 2 tau: past 10 % (ln(10/9) tau), before 90 % (ln 10 tau).
  const double tau = 0.1, t_step = 0.5, t_end = t_step + 2 * tau;
  const Result r = simulate(first_order(tau, t_step, 1.0, true), tight_100_samples(t_end));
  EXPECT_EQ(last(r, "rise_time"), -1.0);
  EXPECT_NEAR(last(r, "settling_2"), t_end - t_step, 1e-14);
  EXPECT_NEAR(last(r, "settling_5"), t_end - t_step, 1e-14);
}

TEST(StepInfo, UnderOvershootOfADipAndCustomLevels) {
  // A non-minimum-phase response, first moving the wrong way: u = 2 y_slow - y_fast, two unit
  // step responses of lags tau = 0.1 and 0.01: u(t) = 2 (1 - e^{-10 t}) - (1 - e^{-100 t}),
  // minimum where u' = 20 e^{-10 t} - 100 e^{-100 t} = 0, t* = ln 5 / 90 (u = -0.505).
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("TransferFunction", "fast", {{"num", {1.0}}, {"den", {0.01, 1.0}}});
  d.add("TransferFunction", "slow", {{"num", {1.0}}, {"den", {0.1, 1.0}}});
  d.add("Sum", "u", {{"signs", "+-"}});
  d.add("Gain", "two", {{"k", 2.0}});
  d.add("StepInfo", "si",
        {{"final", 1.0}, {"rise_low", 0.05}, {"rise_high", 0.95}, {"band_2", 0.01}});
  d.connect("ref.y", "fast.u");
  d.connect("ref.y", "slow.u");
  d.connect("slow.y", "two.u");
  d.connect("two.y", "u.u1");
  d.connect("fast.y", "u.u2");
  d.connect("u.y", "si.u");
  const Result r = simulate(d, tight_100_samples(1.5));
  auto u = [](double t) { return 2 * (1 - std::exp(-t / 0.1)) - (1 - std::exp(-t / 0.01)); };
  const double t_min = std::log(5.0) / 90;
  EXPECT_NEAR(last(r, "undershoot"), -u(t_min), 1e-4);  // sampled: u_dot unconnected
  EXPECT_EQ(last(r, "overshoot"), 0.0);
  const double t05 = bisect([&](double t) { return u(t) - 0.05; }, t_min, 1.0);
  const double t95 = bisect([&](double t) { return u(t) - 0.95; }, t_min, 1.0);
  EXPECT_NEAR(last(r, "rise_time") / (t95 - t05), 1.0, 1e-6);
  // 1 % band: u = 1 - 2 e^{-10 t} + e^{-100 t} = 0.99 (the last crossing, from below).
  const double t_s = bisect([&](double t) { return u(t) - 0.99; }, 0.2, 1.0);
  EXPECT_NEAR(last(r, "settling_2") / t_s, 1.0, 1e-6);
}

TEST(StepInfo, JumpingInputAndInsideTheBandFromTheStart) {
  // u is the Step itself: it jumps through both levels and into the band at t_step, so the
  // rise and settling times are 0.
  Diagram d;
  d.add("Step", "ref", {{"time", 0.25}, {"final", 1.0}});
  d.add("StepInfo", "si", {{"final", 1.0}, {"t_step", 0.25}});
  d.connect("ref.y", "si.u");
  const Result r = simulate(d, tight_100_samples(1.0));
  EXPECT_EQ(last(r, "rise_time"), 0.0);
  EXPECT_EQ(last(r, "settling_2"), 0.0);
  EXPECT_EQ(last(r, "settling_5"), 0.0);
  EXPECT_EQ(last(r, "overshoot"), 0.0);
  EXPECT_EQ(last(r, "peak"), 1.0);
  EXPECT_EQ(last(r, "steady_error"), 0.0);

  // u at the final value all along (a Constant): past both levels at t_step, never outside.
  Diagram c;
  c.add("Constant", "one", {{"value", 1.0}});
  c.add("StepInfo", "si", {{"final", 1.0}, {"t_step", 0.1}});
  c.connect("one.y", "si.u");
  const Result rc = simulate(c, tight_100_samples(1.0));
  EXPECT_EQ(rc.column("si.rise_time").back(), 0.0);
  EXPECT_EQ(rc.column("si.settling_2").back(), 0.0);
  EXPECT_EQ(rc.column("si.t_peak").back(), 0.0);  // the earliest of equal values
}

TEST(StepInfo, ParamErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("StepInfo", "a", Json::object()), ParamError, "final",
                   "missing required parameter");
  EXPECT_THROW_MSG(d.add("StepInfo", "b", {{"final", 1.0}, {"initial", 1.0}}), ParamError, "final",
                   "must differ from initial = 1");
  EXPECT_THROW_MSG(d.add("StepInfo", "c", {{"final", 1.0}, {"band_2", 0.0}}), ParamError, "band_2",
                   "in (0, 1)");
  EXPECT_THROW_MSG(d.add("StepInfo", "e", {{"final", 1.0}, {"band_5", 1.5}}), ParamError, "band_5",
                   "in (0, 1)");
  EXPECT_THROW_MSG(d.add("StepInfo", "f", {{"final", 1.0}, {"rise_high", 1.0}}), ParamError,
                   "rise_high", "in (0, 1)");
  EXPECT_THROW_MSG(d.add("StepInfo", "g", {{"final", 1.0}, {"rise_low", 0.5}, {"rise_high", 0.4}}),
                   ParamError, "rise_high", "must be greater than rise_low = 0.5, got 0.4");
  EXPECT_THROW_MSG(d.add("StepInfo", "h", {{"final", "inf"}}), ParamError, "final");
  // Direct construction checks the same.
  StepInfo::Params p;
  p.rise_low = 0.0;
  EXPECT_THROW_MSG(StepInfo{p}, ParamError, "rise_low", "must be in (0, 1), got 0");
}

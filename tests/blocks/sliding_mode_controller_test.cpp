// SlidingModeController: the control law (eq. 12) against a hand computation and the identity
// S' = -w_n^2 rho sat(S / boundary) on the model (7); the SMC-PID cascade on the paper's
// second-order inner loop against the closed-form sliding response (no overshoot), disturbance
// rejection, the filtered derivative, the ideal sign ending in the chattering guard, and
// parameter errors.
#include "blocksim/blocks/sliding_mode_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/simulator.hpp"
#include "smc_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using smc_test::kWn;
using smc_test::kZeta;

namespace {

SlidingModeController::Params params(double lambda, double rho, double boundary) {
  SlidingModeController::Params p;
  p.w_n = kWn;
  p.zeta = kZeta;
  p.lambda = lambda;
  p.rho = rho;
  p.boundary = boundary;
  return p;
}

Json to_json(const SlidingModeController::Params& p) {
  return SlidingModeController::param_table().to_json(p);
}

// Unit step reference at t_ref -> SMC -> plant (eq. 7), with disturbance `v` at the plant input
// (a DisturbanceSource step of amplitude v at v_onset). y_dot is connected when `measured`.
Diagram cascade(const SlidingModeController::Params& p, bool measured, double v = 0.0,
                double v_onset = 0.0, double t_ref = 0.0) {
  Diagram d;
  d.add("Step", "ref", {{"time", t_ref}});
  d.add("SlidingModeController", "smc", to_json(p));
  d.add("DisturbanceSource", "v", {{"kind", "step"}, {"onset", v_onset}, {"amplitude", v}});
  smc_test::add_plant(d);
  d.connect("ref.y", "smc.y_ref");
  d.connect("y.y", "smc.y");
  if (measured) d.connect("ydot.y", "smc.y_dot");
  d.connect("smc.u", "uv.u1");
  d.connect("v.y", "uv.u2");
  return d;
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// The error e(t) of the nominal loop after a unit reference step at t = 0 (docs/smc.md, 2.3):
// S = lambda - a t until S = boundary at t1 = (lambda - boundary) / a (a = w_n^2 rho), then
// S = boundary e^{-K (t - t1)} (K = a / boundary), and e' = S - lambda e, e(0) = 1.
double sliding_error(double t, double lambda, double rho, double phi) {
  const double a = kWn * kWn * rho, t1 = (lambda - phi) / a, k = a / phi;
  auto reaching = [&](double tt) {
    return 1 - a * tt / lambda + a * (1 - std::exp(-lambda * tt)) / (lambda * lambda);
  };
  if (t <= t1) return reaching(t);
  const double tau = t - t1;
  return reaching(t1) * std::exp(-lambda * tau) +
         phi * (std::exp(-k * tau) - std::exp(-lambda * tau)) / (lambda - k);
}

}  // namespace

TEST(SlidingModeController, ControlLawMatchesEquation12) {
  // y_ref = 0.7, y = 0.2, y' = -1.5, y_ref' = 0.4, y_ref'' = 3 with w_n = 10, zeta = 0.3,
  // lambda = 5, rho = 0.2: e = 0.5, e' = 1.9, S = 4.4, phi_ref = 0.754,
  // u = 0.754 - 0.01 * 1.9 - 0.5 + 0.2 sat(4.4 / boundary). Relative 1e-14.
  SlidingModeController::Params p;
  p.w_n = 10.0;
  p.zeta = 0.3;
  p.lambda = 5.0;
  p.rho = 0.2;
  const std::vector<double> in{0.7, 0.2, -1.5, 0.4, 3.0};
  for (double boundary : {2.0, 10.0}) {
    p.boundary = boundary;
    const SlidingModeController smc(p);
    smc_test::Probe probe(smc, in);
    const double s = 4.4, sat = std::clamp(s / boundary, -1.0, 1.0);
    EXPECT_NEAR(probe.output("e"), 0.5, 1e-15);
    EXPECT_NEAR(probe.output("e_dot"), 1.9, 1e-15);
    EXPECT_NEAR(probe.output("S"), s, 1e-14);
    const double u = probe.output("u");
    EXPECT_NEAR(u, 0.754 - 0.019 - 0.5 + 0.2 * sat, 1e-14);
    // On the model (7) with v = 0 this u gives S' = y_ref'' - y'' + lambda e' = -w_n^2 rho sat.
    const double y_ddot = -2 * 0.3 * 10 * (-1.5) - 100 * 0.2 + 100 * u;
    EXPECT_NEAR(3.0 - y_ddot + 5.0 * 1.9, -100 * 0.2 * sat, 1e-12) << "boundary " << boundary;
  }
}

TEST(SlidingModeController, UnconnectedReferenceDerivativesReadZero) {
  SlidingModeController::Params p;
  p.w_n = 10.0;
  p.zeta = 0.3;
  p.lambda = 5.0;
  p.rho = 0.0;
  const SlidingModeController smc(p);
  smc_test::Probe probe(smc, {0.7, 0.2, -1.5, 0.0, 0.0}, {1, 1, 1, 0, 0});
  // e = 0.5, e' = 1.5, phi_ref = y_ref: u = 0.7 - 0.01 * 1.5 - 0.5.
  EXPECT_NEAR(probe.output("e_dot"), 1.5, 1e-15);
  EXPECT_NEAR(probe.output("u"), 0.7 - 0.015 - 0.5, 1e-15);
}

TEST(SlidingModeController, CascadeMatchesTheClosedFormSlidingResponse) {
  // Nominal plant, exact y': S(0) = lambda, S' = -a (a = w_n^2 rho) until S = boundary at
  // t1 = (lambda - boundary) / a, then S = boundary e^{-K (t - t1)}, K = a / boundary; e solves
  // e' = S - lambda e (closed form in sliding_error()). y <= 1 throughout: no overshoot.
  // Tolerance 1e-7.
  const double lambda = 100, rho = 0.5, phi = 0.05;
  const double t1 = (lambda - phi) / (kWn * kWn * rho);
  SimOptions o = tight_options(0.2, 1e-4);
  o.log_events = true;
  const Result r = simulate(cascade(params(lambda, rho, phi), true), o);
  ASSERT_GE(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].what, "zero crossing \"layer_upper\" (falling)");
  EXPECT_NEAR(r.events[0].t, t1, 1e-9);
  const auto y = r.column("y.y"), s = r.column("smc.S"), e = r.column("smc.e");
  double worst = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    worst = std::max(worst, std::fabs(y[i] - (1 - sliding_error(r.t[i], lambda, rho, phi))));
    EXPECT_NEAR(e[i], 1 - y[i], 1e-15);
    if (r.t[i] > t1 + 1e-9) {
      EXPECT_LE(std::fabs(s[i]), phi * (1 + 1e-6)) << "t = " << r.t[i];
    }
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_LT(max_of(y), 1.0 + 1e-7);  // overshoot < 1e-5 % (the paper: none)
  EXPECT_GT(y.back(), 1 - 1e-6);     // e ~ e^{-lambda t}: settled by t = 0.2
}

TEST(SlidingModeController, ReferenceStepAtAnEventIsHandledAtOnce) {
  // The reference steps at t = 0.05 (a time event): S jumps from 0 to lambda, far outside the
  // layer. sat() is evaluated from S itself, so the response is the closed form shifted by 0.05.
  const double lambda = 100, rho = 0.5, phi = 0.05, t_ref = 0.05;
  const Result r =
      simulate(cascade(params(lambda, rho, phi), true, 0.0, 0.0, t_ref), tight_options(0.2, 1e-4));
  const auto y = r.column("y.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double exact = r.t[i] < t_ref ? 0.0 : 1 - sliding_error(r.t[i] - t_ref, lambda, rho, phi);
    EXPECT_NEAR(y[i], exact, 1e-7) << "t = " << r.t[i];
  }
}

TEST(SlidingModeController, RejectsABoundedDisturbance) {
  // v = 0.3 <= rho = 0.5 from t = 0.1 (alone it would shift y by 30 %): S settles inside the
  // boundary layer at S = -boundary v / rho, so e -> -boundary v / (rho lambda) = -3e-4.
  const double lambda = 100, rho = 0.5, phi = 0.05, v = 0.3;
  const Result r =
      simulate(cascade(params(lambda, rho, phi), true, v, 0.1), tight_options(0.4, 1e-4));
  const auto s = r.column("smc.S"), e = r.column("smc.e");
  // |S| <= boundary once reached (t1 = 5.6 ms); then e' = S - lambda e keeps |e| <= boundary /
  // lambda after the step transient (e(0.1) ~ 6e-5) has decayed.
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] >= 0.01) {
      EXPECT_LE(std::fabs(s[i]), phi * (1 + 1e-6)) << "t = " << r.t[i];
    }
    if (r.t[i] >= 0.15) {
      EXPECT_LE(std::fabs(e[i]), phi / lambda) << "t = " << r.t[i];
    }
  }
  EXPECT_NEAR(s.back(), -phi * v / rho, 1e-8);
  EXPECT_NEAR(e.back(), -phi * v / (rho * lambda), 1e-9);
  EXPECT_LT(max_of(r.column("y.y")), 1.001);  // overshoot < 0.1 %
}

TEST(SlidingModeController, FilteredDerivativeOfARamp) {
  // y = t, y_dot unconnected: y' estimate = (y - z) / tau = 1 - e^{-t/tau} (z(0) = y(0) = 0), so
  // e_dot = -(1 - e^{-t/tau}) with y_ref = 0. Tolerance 1e-8.
  Diagram d;
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("Constant", "one");
  d.add("Integrator", "ramp");
  auto p = params(10.0, 0.0, 0.01);
  p.tau = 0.01;
  d.add("SlidingModeController", "smc", to_json(p));
  d.connect("one.y", "ramp.u");
  d.connect("ramp.y", "smc.y");
  d.connect("zero.y", "smc.y_ref");
  const Result r = simulate(d, tight_options(0.1, 0.001));
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(r.column("smc.e_dot")[i], -(1 - std::exp(-r.t[i] / 0.01)), 1e-8)
        << "t = " << r.t[i];
}

TEST(SlidingModeController, CascadeWithFilteredDerivativeHasNoOvershoot) {
  // Without a measured y', e' comes from the filtered derivative (tau = 2e-5 s). The boundary
  // layer gain K = w_n^2 rho / boundary = 1.8e4 1/s is kept below 1 / tau, so S enters the layer
  // once and stays (with K tau >> 1 the filter's lag makes S cross the layer's edges again and
  // again: more events, still no overshoot; docs/smc.md).
  auto p = params(100.0, 0.5, 1.0);
  p.tau = 2e-5;
  const Result r = simulate(cascade(p, false), tight_options(0.2, 1e-4));
  const auto y = r.column("y.y"), s = r.column("smc.S");
  ASSERT_EQ(r.events.size(), 1u);  // entering the layer
  EXPECT_EQ(r.events[0].what, "zero crossing \"layer_upper\" (falling)");
  EXPECT_LT(max_of(y), 1.001);  // overshoot < 0.1 %
  EXPECT_GT(y.back(), 0.999);
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] > 0.02) {
      EXPECT_LE(std::fabs(s[i]), 1.0) << "t = " << r.t[i];
    }
}

TEST(SlidingModeController, IdealSignEndsInTheChatteringGuard) {
  // boundary = 0: sign(S) is a mode switched at S = 0. S falls linearly from lambda and reaches
  // 0 at t = lambda / (w_n^2 rho); then the mode switches at every step: the engine's guard.
  const double lambda = 100, rho = 0.5;
  SimOptions o;
  o.t_end = 0.1;
  o.output_step = 1e-4;
  try {
    simulate(cascade(params(lambda, rho, 0.0), true), o);
    FAIL() << "expected the chattering guard";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("chattering"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("smc: zero crossing \"sign\""), std::string::npos)
        << e.what();
    EXPECT_NEAR(e.time(), lambda / (kWn * kWn * rho), 1e-6);
    ASSERT_TRUE(e.partial_result());
    EXPECT_LT(max_of(e.partial_result()->column("y.y")), 1.0);
  }
}

TEST(SlidingModeController, ParameterErrors) {
  Diagram d;
  const Json ok = {{"w_n", 10.0}, {"zeta", 0.5}, {"lambda", 5.0}};
  auto with = [&](const char* key, const Json& v) {
    Json j = ok;
    j[key] = v;
    return j;
  };
  EXPECT_NO_THROW(d.add("SlidingModeController", "good", ok));
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", {{"zeta", 0.5}, {"lambda", 5.0}}),
                   ParamError, "block \"c\" (type SlidingModeController)",
                   "parameter \"w_n\": missing required parameter");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", {{"w_n", 10.0}, {"lambda", 5.0}}),
                   ParamError, "parameter \"zeta\": missing required parameter");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", {{"w_n", 10.0}, {"zeta", 0.5}}), ParamError,
                   "parameter \"lambda\": missing required parameter");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", with("w_n", 0.0)), ParamError,
                   "parameter \"w_n\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", with("zeta", -0.1)), ParamError,
                   "parameter \"zeta\": must be >= 0, got -0.1");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", with("lambda", 0.0)), ParamError,
                   "parameter \"lambda\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", with("rho", -1.0)), ParamError,
                   "parameter \"rho\": must be >= 0, got -1");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", with("boundary", -0.5)), ParamError,
                   "parameter \"boundary\": must be >= 0, got -0.5");
  EXPECT_THROW_MSG(d.add("SlidingModeController", "c", with("tau", 0.0)), ParamError,
                   "parameter \"tau\": must be > 0, got 0");
}

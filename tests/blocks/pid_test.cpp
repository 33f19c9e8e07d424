// PID: closed-form responses of each term, anti-windup against hand-computed piecewise
// solutions, and the discrete form against its difference equations.
#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// PID with input "error" driven by e(t) = e0 for t < 1 and e1 from t = 1 (a Step).
Result error_step_response(const Json& pid, double e0, double e1, double t_end) {
  Diagram d;
  d.add("Step", "e", {{"time", 1.0}, {"initial", e0}, {"final", e1}});
  Json p = pid;
  p["input"] = "error";
  d.add("PID", "pid", p);
  d.connect("e.y", "pid.e");
  return simulate(d, tight_options(t_end, 0.05));
}

}  // namespace

TEST(Pid, PiLoopOnAnIntegratorMatchesClosedForm) {
  // Plant 1/s, PI 3 + 2/s: Y/R = (3s + 2)/((s+1)(s+2)), step: y = 1 + e^-t - 2 e^-2t
  Diagram d;
  d.add("Step", "r", {{"time", 0.0}});
  d.add("PID", "pid", {{"kp", 3.0}, {"ki", 2.0}});
  d.add("Integrator", "plant");
  d.connect("r.y", "pid.r");
  d.connect("plant.y", "pid.y");
  d.connect("pid.u", "plant.u");
  const Result r = simulate(d, tight_options(5.0, 0.1));
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(r.column("plant.y")[i], 1 + std::exp(-t) - 2 * std::exp(-2 * t), 1e-8);
  }
}

TEST(Pid, FilteredDerivativeOfARamp) {
  // e = t, D(s) = kd N s/(s + N): u = kd (1 - e^{-N t}); tf = 0.1 is N = 10.
  Diagram d;
  d.add("Constant", "one");
  d.add("Integrator", "ramp");
  d.add("PID", "pid", {{"kp", 0.0}, {"kd", 2.0}, {"tf", 0.1}, {"input", "error"}});
  d.connect("one.y", "ramp.u");
  d.connect("ramp.y", "pid.e");
  const Result r = simulate(d, tight_options(1.0, 0.05));
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(r.column("pid.u")[i], 2 * (1 - std::exp(-10 * r.t[i])), 1e-8);
}

TEST(Pid, SetpointWeights) {
  // r = 1 step at 0, y = 0: u = kp b + ki t + kd N c e^{-N t}
  Diagram d;
  d.add("Step", "r", {{"time", 0.0}});
  d.add("Constant", "y", {{"value", {0.0}}});
  d.add("PID", "pid",
        {{"kp", 2.0}, {"ki", 3.0}, {"kd", 0.5}, {"n", 20.0}, {"b", 0.25}, {"c", 0.5}});
  d.connect("r.y", "pid.r");
  d.connect("y.y", "pid.y");
  const Result r = simulate(d, tight_options(0.5, 0.05));
  for (std::size_t i = 1; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(r.column("pid.u")[i], 2 * 0.25 + 3 * t + 0.5 * 20 * 0.5 * std::exp(-20 * t), 1e-7)
        << "t = " << t;
  }
}

TEST(Pid, WindupWithoutAntiWindup) {
  // kp 0.5, ki 1, |u| <= 1, e = +1 then -1 from t = 1: I = t, then 2 - t; v = e/2 + I.
  const Result r = error_step_response({{"kp", 0.5}, {"ki", 1.0}, {"u_min", -1.0}, {"u_max", 1.0}},
                                       1.0, -1.0, 3.0);
  for (double t : {0.2, 0.4, 0.8, 1.2, 1.6, 2.0, 2.4, 2.8}) {
    const double v = t < 1 ? 0.5 + t : -0.5 + 2 - t;
    EXPECT_NEAR(r.at("pid.u", t), std::clamp(v, -1.0, 1.0), 1e-8) << "t = " << t;
  }
}

TEST(Pid, ClampingStopsTheIntegratorWhileSaturated) {
  // I stops at 0.5 (where v reaches 1) until e turns: then I = 0.5 - (t - 1), v = -(t - 1).
  // Tolerance: within ki / kt = 1e-4 of the exact kinks (the clamp tracks a limit at rate kt).
  const Result r = error_step_response(
      {{"kp", 0.5}, {"ki", 1.0}, {"u_min", -1.0}, {"u_max", 1.0}, {"anti_windup", "clamping"}}, 1.0,
      -1.0, 3.0);
  for (double t : {0.2, 0.4, 0.8, 1.2, 1.6, 2.0, 2.4, 2.8}) {
    const double v = t < 0.5 ? 0.5 + t : (t < 1 ? 1.0 : -(t - 1));
    EXPECT_NEAR(r.at("pid.u", t), std::clamp(v, -1.0, 1.0), 1e-4) << "t = " << t;
  }
}

TEST(Pid, BackCalculationBleedsTheIntegrator) {
  // While saturated (t in [0.5, 1)): I' = 1 + kb (1 - (0.5 + I)), I(0.5) = 0.5
  //   -> I = 0.5 + (1 - e^{-kb (t - 0.5)}) / kb; after t = 1 unsaturated: I' = -1.
  const double kb = 2.0;
  const Result r = error_step_response({{"kp", 0.5},
                                        {"ki", 1.0},
                                        {"u_min", -1.0},
                                        {"u_max", 1.0},
                                        {"anti_windup", "back_calculation"},
                                        {"kb", kb}},
                                       1.0, -1.0, 3.0);
  const double i1 = 0.5 + (1 - std::exp(-kb * 0.5)) / kb;
  for (double t : {0.2, 0.4, 0.6, 0.8, 1.2, 1.6, 2.0, 2.4}) {
    double v;
    if (t < 0.5)
      v = 0.5 + t;
    else if (t < 1)
      v = 0.5 + 0.5 + (1 - std::exp(-kb * (t - 0.5))) / kb;
    else
      v = -0.5 + i1 - (t - 1);
    EXPECT_NEAR(r.at("pid.u", t), std::clamp(v, -1.0, 1.0), 1e-7) << "t = " << t;
  }
}

TEST(Pid, SaturatedLoopRecoversFasterWithAntiWindup) {
  // Plant 1/(s+1), PI 2 + 5/s, |u| <= 1.2, r = 1: the windup overshoot is the larger one.
  auto peak = [](const std::string& aw) {
    Diagram d;
    d.add("Step", "r", {{"time", 0.0}});
    d.add("PID", "pid",
          {{"kp", 2.0}, {"ki", 5.0}, {"u_min", -1.2}, {"u_max", 1.2}, {"anti_windup", aw}});
    d.add("TransferFunction", "plant", {{"num", {1.0}}, {"den", {1.0, 1.0}}});
    d.connect("r.y", "pid.r");
    d.connect("plant.y", "pid.y");
    d.connect("pid.u", "plant.u");
    const Result res = simulate(d, tight_options(10.0, 0.01));
    double m = 0;
    for (double y : res.column("plant.y")) m = std::max(m, y);
    EXPECT_NEAR(res.column("plant.y").back(), 1.0, 1e-3);
    return m;
  };
  const double none = peak("none"), clamping = peak("clamping");
  EXPECT_GT(none, 1.05);
  EXPECT_LT(clamping, none - 0.03);
}

TEST(Pid, DiscreteMatchesItsDifferenceEquations) {
  const double T = 0.1, kp = 1.0, ki = 2.0, kd = 0.5, n = 5.0;
  Diagram d;
  d.add("Constant", "one");
  d.add("Integrator", "ramp");  // e = t
  d.add("PID", "pid",
        {{"kp", kp}, {"ki", ki}, {"kd", kd}, {"n", n}, {"sample_time", T}, {"input", "error"}});
  d.connect("one.y", "ramp.u");
  d.connect("ramp.y", "pid.e");
  SimOptions opt = tight_options(1.0, 0.05);
  const Result r = simulate(d, opt);
  double I = 0, F = 0;
  for (int k = 0; k <= 10; ++k) {
    const double tk = k * T, e = tk;
    const double u = kp * e + I + kd * n * (e - F);
    EXPECT_NEAR(r.at("pid.u", tk), u, 1e-12) << "k = " << k;
    if (k < 10) {
      EXPECT_NEAR(r.at("pid.u", tk + T / 2), u, 1e-12) << "held between hits";
    }
    I += T * ki * e;
    F += T * n * (e - F);
  }
  EXPECT_EQ(r.stats.sample_hits, 11);
}

TEST(Pid, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("PID", "pid", {{"u_min", 1.0}, {"u_max", -1.0}}), ParamError,
                   "block \"pid\" (type PID): parameter \"u_max\": must be greater than u_min");
  EXPECT_THROW_MSG(d.add("PID", "pid", {{"n", 0.0}}), ParamError, "parameter \"n\": must be > 0");
  EXPECT_THROW_MSG(d.add("PID", "pid", {{"anti_windup", "clamp"}}), ParamError,
                   "parameter \"anti_windup\": must be one of none, clamping, back_calculation",
                   "did you mean \"clamping\"?");
  EXPECT_THROW_MSG(d.add("PID", "pid", {{"sample_time", -0.1}}), ParamError,
                   "parameter \"sample_time\": must be >= 0");
  EXPECT_THROW_MSG(d.add("PID", "pid", {{"k_p", 1.0}}), ParamError, "did you mean \"kp\"?");
}

// BallScrewActuator: voltage steps against the closed form of
// X/V = K_m K_a K_i / (s (J_m s + B_m)), the load-torque input, initial conditions, the voltage
// saturation (a step past the limit at an event, and a ramp whose corner is located), and
// parameter errors.
#include "blocksim/blocks/ball_screw_actuator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// Table II.
constexpr double kKa = 2, kKi = 440, kKm = 0.1815, kBm = 33, kJm = 0.3228;
constexpr double kTm = kJm / kBm;  // mechanical time constant, 9.78 ms

// Motor speed and position for a constant net torque T from (x0, w0) at t = 0.
struct Motion {
  double x, w;
};
Motion constant_torque(double T, double t, double x0 = 0, double w0 = 0) {
  const double w_inf = T / kBm, decay = std::exp(-t / kTm);
  return {x0 + kKm * (w_inf * t + (w0 - w_inf) * kTm * (1 - decay)), w_inf + (w0 - w_inf) * decay};
}

// Checks position/velocity against `exact` with |error| <= 1e-8 max(1, |value|).
template <class F>
void expect_motion(const Result& r, F exact) {
  const auto x = r.column("act.position"), v = r.column("act.velocity");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const Motion m = exact(r.t[i]);
    EXPECT_NEAR(x[i], m.x, 1e-8 * std::max(1.0, std::fabs(m.x))) << "t = " << r.t[i];
    EXPECT_NEAR(v[i], kKm * m.w, 1e-8 * std::max(1.0, std::fabs(kKm * m.w))) << "t = " << r.t[i];
  }
}

}  // namespace

TEST(BallScrewActuator, DefaultsAreTableII) {
  const BallScrewActuator::Params p;
  EXPECT_EQ(p.k_a, kKa);
  EXPECT_EQ(p.k_i, kKi);
  EXPECT_EQ(p.k_m, kKm);
  EXPECT_EQ(p.b_m, kBm);
  EXPECT_EQ(p.j_m, kJm);
  EXPECT_EQ(p.v_max, kInfinity);
  const BallScrewActuator a(p);
  EXPECT_TRUE(a.zero_crossings().empty());  // no saturation, no zero crossings
  EXPECT_EQ(a.num_states(), 2);
}

TEST(BallScrewActuator, VoltageStepMatchesTheTransferFunction) {
  // V = 1.5 from t = 0: x(t) = K_m T/B_m (t - tm (1 - e^{-t/tm})), T = K_a K_i V, tm = J_m/B_m,
  // the step response of K_m K_a K_i / (s (J_m s + B_m)). Relative tolerance 1e-8.
  Diagram d;
  d.add("Constant", "v", {{"value", {1.5}}});
  d.add("BallScrewActuator", "act");
  d.connect("v.y", "act.V");
  const Result r = simulate(d, tight_options(0.1, 1e-3, 1e-12, 1e-14));
  const double T = kKa * kKi * 1.5;
  expect_motion(r, [&](double t) { return constant_torque(T, t); });
  for (double q : r.column("act.torque")) EXPECT_EQ(q, T);
}

TEST(BallScrewActuator, LoadTorqueIsSubtractedAtTheShaft) {
  // A load of 60 % of the motor torque (the paper's Fig. 6): net torque 0.4 T.
  Diagram d;
  d.add("Constant", "v", {{"value", {1.0}}});
  d.add("Constant", "load", {{"value", {0.6 * kKa * kKi}}});
  d.add("BallScrewActuator", "act");
  d.connect("v.y", "act.V");
  d.connect("load.y", "act.load");
  const Result r =
      simulate(d, tight_options(0.5, 1e-3, 1e-12, 1e-14));  // 51 time constants: at the final speed
  expect_motion(r, [&](double t) { return constant_torque(0.4 * kKa * kKi, t); });
  EXPECT_NEAR(r.column("act.velocity").back(), kKm * 0.4 * kKa * kKi / kBm, 1e-8);
}

TEST(BallScrewActuator, InitialConditionsDecay) {
  // V = 0, x0 = 0.2, w0 = 5: w = w0 e^{-t/tm}, x = x0 + K_m w0 tm (1 - e^{-t/tm}).
  Diagram d;
  d.add("Constant", "v", {{"value", {0.0}}});
  d.add("BallScrewActuator", "act", {{"x0", 0.2}, {"w0", 5.0}});
  d.connect("v.y", "act.V");
  const Result r = simulate(d, tight_options(0.1, 1e-3, 1e-12, 1e-14));
  expect_motion(r, [&](double t) { return constant_torque(0.0, t, 0.2, 5.0); });
}

TEST(BallScrewActuator, VoltageStepPastTheLimitIsSaturatedAtOnce) {
  // V steps from 0 to -3 at t = 0.02 (a time event) with v_max = 1: the torque is -K_a K_i from
  // the step on, although V jumped past the limit without crossing it continuously.
  Diagram d;
  d.add("Step", "v", {{"time", 0.02}, {"final", -3.0}});
  d.add("BallScrewActuator", "act", {{"v_max", 1.0}});
  d.connect("v.y", "act.V");
  const Result r = simulate(d, tight_options(0.1, 1e-3, 1e-12, 1e-14));
  const double T = -kKa * kKi;
  expect_motion(r, [&](double t) {
    return t < 0.02 ? Motion{0, 0} : constant_torque(T, t - 0.02);
  });
  const auto q = r.column("act.torque");
  for (std::size_t i = 0; i < r.t.size(); ++i) EXPECT_EQ(q[i], r.t[i] < 0.02 ? 0.0 : T);
}

TEST(BallScrewActuator, RampVoltageSaturatesAtALocatedCorner) {
  // V = 10 t reaches v_max = 1 at t1 = 0.1 (zero crossing "v_upper", located to 1e-9). Torque
  // T = c t (c = 10 K_a K_i) until t1, then T1 = K_a K_i. Closed forms:
  //   t <= t1: w = (c/B)(t - tm (1 - e^{-t/tm})), x = K_m (c/B)(t^2/2 - tm t + tm^2 (1 -
  //   e^{-t/tm})) t >  t1: the constant-torque solution from (x1, w1).
  Diagram d;
  d.add("Constant", "slope", {{"value", {10.0}}});
  d.add("Integrator", "v");
  d.add("BallScrewActuator", "act", {{"v_max", 1.0}});
  d.connect("slope.y", "v.u");
  d.connect("v.y", "act.V");
  const Result r = simulate(d, tight_options(0.3, 1e-3, 1e-12, 1e-14));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].what, "zero crossing \"v_upper\" (rising)");
  EXPECT_NEAR(r.events[0].t, 0.1, 1e-9);
  const double c = 10 * kKa * kKi, t1 = 0.1, T1 = kKa * kKi;
  auto ramp = [&](double t) {
    const double decay = std::exp(-t / kTm);
    return Motion{kKm * c / kBm * (t * t / 2 - kTm * t + kTm * kTm * (1 - decay)),
                  c / kBm * (t - kTm * (1 - decay))};
  };
  const Motion m1 = ramp(t1);
  expect_motion(
      r, [&](double t) { return t <= t1 ? ramp(t) : constant_torque(T1, t - t1, m1.x, m1.w); });
  const auto q = r.column("act.torque");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(q[i], kKa * kKi * std::min(10 * r.t[i], 1.0), 1e-9 * T1) << "t = " << r.t[i];
}

TEST(BallScrewActuator, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("BallScrewActuator", "a", {{"j_m", 0.0}}), ParamError,
                   "block \"a\" (type BallScrewActuator)", "parameter \"j_m\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("BallScrewActuator", "a", {{"b_m", -1.0}}), ParamError,
                   "parameter \"b_m\": must be >= 0, got -1");
  EXPECT_THROW_MSG(d.add("BallScrewActuator", "a", {{"k_a", 0.0}}), ParamError,
                   "parameter \"k_a\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("BallScrewActuator", "a", {{"k_i", -440.0}}), ParamError,
                   "parameter \"k_i\": must be > 0, got -440");
  EXPECT_THROW_MSG(d.add("BallScrewActuator", "a", {{"k_m", 0.0}}), ParamError,
                   "parameter \"k_m\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("BallScrewActuator", "a", {{"v_max", 0.0}}), ParamError,
                   "parameter \"v_max\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("BallScrewActuator", "a", {{"x0", "inf"}}), ParamError,
                   "parameter \"x0\": expected a number");
  EXPECT_NO_THROW(d.add("BallScrewActuator", "ok", {{"v_max", "inf"}, {"b_m", 0.0}}));
}

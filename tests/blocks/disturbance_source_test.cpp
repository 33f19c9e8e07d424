// DisturbanceSource: every kind against its formula, exact event times of the onset and the pulse
// edges, a start after the onset, the noise as a pure seeded function of t (identical across runs
// and solver settings, different across seeds) with plausible statistics, and parameter errors.
#include "blocksim/blocks/disturbance_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// The source alone, logged at `times` (and at every event, before and after).
Result run(const Json& params, double t_end, std::vector<double> times, double t_start = 0.0) {
  Diagram d;
  d.add("DisturbanceSource", "d", params);
  SimOptions o;
  o.t_start = t_start;
  o.t_end = t_end;
  o.output_times = std::move(times);
  o.log_events = true;
  return simulate(d, o);
}

// Times offset from a 0.01 grid so that none falls on an edge.
std::vector<double> off_grid(double t_end) {
  std::vector<double> t;
  for (int k = 0; 0.01 * k + 0.005 < t_end; ++k) t.push_back(0.01 * k + 0.005);
  return t;
}

// The logged value at exactly time t after any event there (the last row at t).
double value_at(const Result& r, double t) {
  double v = NAN;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] == t) v = r.column("d.y")[i];
  return v;
}

struct Stats {
  double mean, std;
};
Stats stats(const std::vector<double>& v) {
  double s = 0, s2 = 0;
  for (double x : v) s += x;
  const double m = s / static_cast<double>(v.size());
  for (double x : v) s2 += (x - m) * (x - m);
  return {m, std::sqrt(s2 / static_cast<double>(v.size() - 1))};
}

}  // namespace

TEST(DisturbanceSource, StepSwitchesExactlyAtTheOnset) {
  const Result r = run({{"kind", "step"}, {"onset", 0.5}, {"amplitude", 2.0}}, 1.0, off_grid(1.0));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].t, 0.5);  // a time event: hit exactly
  EXPECT_EQ(r.events[0].what, "time event");
  EXPECT_EQ(value_at(r, 0.5), 2.0);  // right-continuous
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] != 0.5) {
      EXPECT_EQ(r.column("d.y")[i], r.t[i] < 0.5 ? 0.0 : 2.0);
    }
}

TEST(DisturbanceSource, PulseEdgesAreExactTimeEvents) {
  // onset 0.2, period 0.5, duty 0.3, amplitude 3: high on [0.2 + 0.5k, 0.35 + 0.5k).
  const Json p = {
      {"kind", "pulse"}, {"onset", 0.2}, {"period", 0.5}, {"duty", 0.3}, {"amplitude", 3.0}};
  const Result r = run(p, 2.0, off_grid(2.0));
  ASSERT_EQ(r.events.size(), 8u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.events[2 * k].t, 0.2 + 0.5 * k, 1e-15);
    EXPECT_NEAR(r.events[2 * k + 1].t, 0.2 + 0.5 * k + 0.15, 1e-15);
    EXPECT_EQ(value_at(r, r.events[2 * k].t), 3.0);
    EXPECT_EQ(value_at(r, r.events[2 * k + 1].t), 0.0);
  }
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i], tau = t - 0.2;
    bool is_edge = false;
    for (const auto& e : r.events) is_edge = is_edge || e.t == t;
    if (is_edge) continue;
    const double expected = tau >= 0 && std::fmod(tau, 0.5) < 0.15 ? 3.0 : 0.0;
    EXPECT_EQ(r.column("d.y")[i], expected) << "t = " << t;
  }
}

TEST(DisturbanceSource, PulseStartedAfterTheOnsetIsInPhase) {
  // From t0 = 1.3 (tau mod period = 0.1 < 0.15: high), the next edge is the fall at 1.35.
  const Json p = {
      {"kind", "pulse"}, {"onset", 0.2}, {"period", 0.5}, {"duty", 0.3}, {"amplitude", 3.0}};
  const Result r = run(p, 1.8, {1.3, 1.34, 1.36, 1.71}, 1.3);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].t, 1.35, 1e-15);
  EXPECT_NEAR(r.events[1].t, 1.7, 1e-15);
  EXPECT_EQ(value_at(r, 1.3), 3.0);
  EXPECT_EQ(value_at(r, 1.34), 3.0);
  EXPECT_EQ(value_at(r, 1.36), 0.0);
  EXPECT_EQ(value_at(r, 1.71), 3.0);
}

TEST(DisturbanceSource, RampHasItsAmplitudeAsSlope) {
  const Result r = run({{"kind", "ramp"}, {"onset", 1.0}, {"amplitude", 0.5}}, 3.0, off_grid(3.0));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].t, 1.0);  // the kink is a time event, never inside a step
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(r.column("d.y")[i], r.t[i] < 1 ? 0.0 : 0.5 * (r.t[i] - 1.0), 1e-15);
}

TEST(DisturbanceSource, SineStartsAtItsPhase) {
  // 1.5 sin(2 pi 2 (t - 0.25) + 0.3) from t = 0.25; at the onset it jumps to 1.5 sin(0.3).
  const Json p = {
      {"kind", "sine"}, {"onset", 0.25}, {"amplitude", 1.5}, {"frequency", 2.0}, {"phase", 0.3}};
  const Result r = run(p, 2.0, off_grid(2.0));
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(value_at(r, 0.25), 1.5 * std::sin(0.3), 1e-15);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double expected = t < 0.25 ? 0.0 : 1.5 * std::sin(2 * M_PI * 2 * (t - 0.25) + 0.3);
    if (t != 0.25) {
      EXPECT_NEAR(r.column("d.y")[i], expected, 1e-14) << "t = " << t;
    }
  }
}

TEST(DisturbanceSource, NoiseIsAPureSeededFunctionOfTime) {
  // y(t) = amplitude * smooth_noise(seed, bandwidth t) for t >= onset, bit for bit, whatever the
  // solver does: two runs, and a run with another method, tolerances and a state (so other
  // evaluation times), give identical values.
  const Json p = {
      {"kind", "noise"}, {"onset", 0.5}, {"amplitude", 0.2}, {"bandwidth", 50.0}, {"seed", 7}};
  const auto times = off_grid(2.0);
  const Result a = run(p, 2.0, times), b = run(p, 2.0, times);
  Diagram d;
  d.add("DisturbanceSource", "d", p);
  d.add("Integrator", "i");  // a state, so the solver really steps
  d.connect("d.y", "i.u");
  SimOptions o;
  o.t_end = 2.0;
  o.output_times = times;
  o.method = Method::Adams;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  const Result c = simulate(d, o);
  ASSERT_EQ(a.t, b.t);
  EXPECT_EQ(a.column("d.y"), b.column("d.y"));
  ASSERT_EQ(c.t, times);
  std::size_t ia = 0;
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    while (a.t[ia] != c.t[i]) ++ia;
    EXPECT_EQ(c.column("d.y")[i], a.column("d.y")[ia]) << "t = " << c.t[i];
    const double expected = c.t[i] < 0.5 ? 0.0 : 0.2 * smooth_noise(7, 50.0 * c.t[i]);
    EXPECT_EQ(c.column("d.y")[i], expected) << "t = " << c.t[i];
  }
  // The step is limited to one knot interval (1 / bandwidth = 0.02 s): >= 75 steps over 1.5 s.
  EXPECT_GE(c.stats.steps, 75);
  // The integral of the noise matches a fine trapezoidal quadrature of the same function.
  double integral = 0;
  const int n = 150000;
  const double span = c.t.back() - 0.5;
  for (int k = 0; k < n; ++k) {
    const double t0 = 0.5 + span * k / n, t1 = 0.5 + span * (k + 1) / n;
    integral += 0.5 * (t1 - t0) * 0.2 * (smooth_noise(7, 50 * t0) + smooth_noise(7, 50 * t1));
  }
  EXPECT_NEAR(c.column("i.y").back(), integral, 1e-7);
}

TEST(DisturbanceSource, DifferentSeedsGiveDifferentNoise) {
  const auto times = off_grid(1.0);
  const Result a = run({{"kind", "noise"}, {"onset", 0.0}, {"seed", 1}}, 1.0, times);
  const Result b = run({{"kind", "noise"}, {"onset", 0.0}, {"seed", 2}}, 1.0, times);
  const auto ya = a.column("d.y"), yb = b.column("d.y");
  int same = 0;
  for (std::size_t i = 0; i < ya.size(); ++i) same += ya[i] == yb[i];
  EXPECT_EQ(same, 0);
  // and their correlation is small (100 samples over 10 knots: |r| < 0.7 is ~ 2 sigma)
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ya.size(); ++i) {
    sab += ya[i] * yb[i];
    saa += ya[i] * ya[i];
    sbb += yb[i] * yb[i];
  }
  EXPECT_LT(std::fabs(sab / std::sqrt(saa * sbb)), 0.7);
}

TEST(DisturbanceSource, KnotValuesAreStandardNormal) {
  // 10^6 knots: mean 0 +- 0.005 (5 sigma), std 1 +- 0.005, P(|v| < 1.96) = 0.95 +- 0.002.
  std::vector<double> v;
  v.reserve(1000000);
  for (std::int64_t k = -500000; k < 500000; ++k) v.push_back(noise_knot(42, k));
  const Stats s = stats(v);
  EXPECT_NEAR(s.mean, 0.0, 0.005);
  EXPECT_NEAR(s.std, 1.0, 0.005);
  double inside = 0;
  for (double x : v) inside += std::fabs(x) < 1.959963985 ? 1 : 0;
  EXPECT_NEAR(inside / static_cast<double>(v.size()), 0.95, 0.002);
  EXPECT_EQ(noise_knot(42, 123), noise_knot(42, 123));
  EXPECT_NE(noise_knot(42, 123), noise_knot(43, 123));
}

TEST(DisturbanceSource, SmoothNoiseHasUnitVarianceAndShortMemory) {
  // n(s) is N(0, 1) at every s. Over 10^5 knots (20 samples per knot): mean 0 +- 0.02,
  // std 1 +- 0.02; correlation > 0.99 at a lag of 0.05 knot (smooth) and ~0 (|r| < 0.02) at a
  // lag of 4 knots (no common knot values).
  const int per_knot = 20, knots = 100000;
  std::vector<double> v;
  v.reserve(per_knot * knots);
  for (int i = 0; i < per_knot * knots; ++i) v.push_back(smooth_noise(3, i / double(per_knot)));
  const Stats s = stats(v);
  EXPECT_NEAR(s.mean, 0.0, 0.02);
  EXPECT_NEAR(s.std, 1.0, 0.02);
  auto corr = [&](std::size_t lag) {
    double c = 0;
    for (std::size_t i = 0; i + lag < v.size(); ++i) c += (v[i] - s.mean) * (v[i + lag] - s.mean);
    return c / static_cast<double>(v.size() - lag) / (s.std * s.std);
  };
  EXPECT_GT(corr(1), 0.99);
  EXPECT_LT(std::fabs(corr(4 * per_knot)), 0.02);
  // The value at a knot is not the knot's normal: the spline blends its neighbours.
  EXPECT_NE(smooth_noise(3, 10.0), noise_knot(3, 10));
}

TEST(DisturbanceSource, NoiseStatisticsOverALongRun) {
  // 2000 knots of simulated noise (bandwidth 100 Hz over 20 s), amplitude 0.5: sample mean and
  // std within 0.15 and 10 % of (0, 0.5) (about 4 standard errors); zero before the onset.
  std::vector<double> times;
  for (int k = 0; k <= 20000; ++k) times.push_back(k * 0.001);
  const Result r = run(
      {{"kind", "noise"}, {"onset", 0.0}, {"amplitude", 0.5}, {"bandwidth", 100.0}, {"seed", 11}},
      20.0, times);
  const Stats s = stats(r.column("d.y"));
  EXPECT_NEAR(s.mean, 0.0, 0.15 * 0.5);
  EXPECT_NEAR(s.std, 0.5, 0.05);
  const Result late = run({{"kind", "noise"}, {"onset", 0.5}}, 1.0, off_grid(1.0));
  for (std::size_t i = 0; i < late.t.size(); ++i)
    if (late.t[i] < 0.5) {
      EXPECT_EQ(late.column("d.y")[i], 0.0);
    }
}

TEST(DisturbanceSource, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(
      d.add("DisturbanceSource", "d", {{"kind", "square"}}), ParamError,
      "block \"d\" (type DisturbanceSource)",
      "parameter \"kind\": must be one of step, pulse, ramp, sine, noise, got \"square\"");
  EXPECT_THROW_MSG(d.add("DisturbanceSource", "d", {{"duty", 1.0}}), ParamError,
                   "parameter \"duty\": must be in (0, 1), got 1");
  EXPECT_THROW_MSG(d.add("DisturbanceSource", "d", {{"duty", 0.0}}), ParamError,
                   "parameter \"duty\": must be in (0, 1), got 0");
  EXPECT_THROW_MSG(d.add("DisturbanceSource", "d", {{"period", 0.0}}), ParamError,
                   "parameter \"period\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("DisturbanceSource", "d", {{"frequency", -1.0}}), ParamError,
                   "parameter \"frequency\": must be >= 0, got -1");
  EXPECT_THROW_MSG(d.add("DisturbanceSource", "d", {{"bandwidth", 0.0}}), ParamError,
                   "parameter \"bandwidth\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("DisturbanceSource", "d", {{"seed", -1}}), ParamError,
                   "parameter \"seed\": must be >= 0, got -1");
  EXPECT_THROW_MSG(d.add("DisturbanceSource", "d", {{"seed", 1.5}}), ParamError,
                   "parameter \"seed\": expected an integer, got 1.5");
}

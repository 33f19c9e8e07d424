// Lookup1D: linear, nearest and cubic (natural spline) interpolation against independent
// references, clip and linear extrapolation, the switching points located by zero crossings to
// 1e-8, the integral of the output (smooth between events), a snapshot continuation, and
// parameter errors.
#include "blocksim/blocks/lookup_1d.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "continuation_support.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const std::vector<double> kBp{-1.5, -0.5, 0.2, 1.0};
const std::vector<double> kV{3.0, -1.0, 0.5, 2.0};

// Independent reference: linear interpolation by search; outside, held or the end line.
double linear_ref(double u, bool extrapolate) {
  const std::size_t n = kBp.size();
  if (!extrapolate) u = std::clamp(u, kBp.front(), kBp.back());
  std::size_t i = 0;
  while (i + 2 < n && u >= kBp[i + 1]) ++i;
  return kV[i] + (kV[i + 1] - kV[i]) * (u - kBp[i]) / (kBp[i + 1] - kBp[i]);
}

double nearest_ref(double u) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < kBp.size(); ++i)
    if (std::fabs(u - kBp[i]) <= std::fabs(u - kBp[best])) best = i;
  return kV[best];
}

// u = amplitude sin(t) through the lookup into an integrator.
Diagram sine_through(const Json& params, double amplitude = 2.0) {
  Diagram d;
  d.add("Sine", "src", {{"amplitude", amplitude}});
  d.add("Lookup1D", "lut", params);
  d.add("Integrator", "i");
  d.connect("src.y", "lut.u");
  d.connect("lut.y", "i.u");
  return d;
}

// u = t - 2 (an integrator of 1 from -2): the table is swept once, left to right.
Diagram ramp_through(const Json& params) {
  Diagram d;
  d.add("Constant", "one", {{"value", {1.0}}});
  d.add("Integrator", "u", {{"x0", {-2.0}}});
  d.add("Lookup1D", "lut", params);
  d.connect("one.y", "u.u");
  d.connect("u.y", "lut.u");
  return d;
}

Json table_params(const char* method, const char* extrapolation) {
  return {
      {"breakpoints", kBp}, {"table", kV}, {"method", method}, {"extrapolation", extrapolation}};
}

// Every zero crossing of the lookup in r is at a switching point of u = a sin(t) to 1e-8.
void expect_events_on(const Result& r, const std::vector<double>& points, double a) {
  ASSERT_FALSE(r.events.empty());
  for (const auto& e : r.events) {
    if (e.block != "lut") continue;
    double gap = kInfinity;
    for (double p : points) gap = std::min(gap, std::fabs(a * std::sin(e.t) - p));
    EXPECT_LT(gap, 1e-8) << e.what << " at t = " << e.t;
  }
}

// Number of times a sin(t), t in (0, t_end], crosses each of `points`.
int crossings(const std::vector<double>& points, double a, double t_end) {
  int n = 0;
  const int steps = 200000;
  for (double p : points)
    for (int k = 0; k < steps; ++k) {
      const double t0 = t_end * k / steps, t1 = t_end * (k + 1) / steps;
      if ((a * std::sin(t0) - p) * (a * std::sin(t1) - p) < 0) ++n;
    }
  return n;
}

}  // namespace

TEST(Lookup1D, LinearClipAgainstReferenceAndBreakpointsLocated) {
  const Result r = simulate(sine_through(table_params("linear", "clip")),
                            continuation_test::tight_off_events(10.0));
  const auto y = r.column("lut.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], linear_ref(2.0 * std::sin(r.t[i]), false), 1e-9) << "t = " << r.t[i];
  expect_events_on(r, kBp, 2.0);
  EXPECT_EQ(static_cast<int>(r.events.size()), crossings(kBp, 2.0, 10.0));
}

TEST(Lookup1D, IntegralIsSmoothBetweenEvents) {
  // Simpson on a fine grid between the switching instants (the integrand is smooth there).
  const double t_end = 4.0;
  SimOptions o = continuation_test::tight_off_events(t_end);
  o.output_times = {t_end};
  const Result r = simulate(sine_through(table_params("linear", "clip")), o);
  std::vector<double> cuts{0.0};
  for (const auto& e : r.events) cuts.push_back(e.t);
  cuts.push_back(t_end);
  double area = 0.0;
  for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
    const int n = 2000;
    const double h = (cuts[c + 1] - cuts[c]) / n;
    auto f = [&](int k) { return linear_ref(2.0 * std::sin(cuts[c] + k * h), false); };
    double s = f(0) + f(n);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(k);
    area += s * h / 3.0;
  }
  EXPECT_NEAR(r.column("i.y").back(), area, 1e-8);
}

TEST(Lookup1D, LinearExtrapolationContinuesTheEndSegments) {
  const Result r = simulate(ramp_through(table_params("linear", "linear")),
                            continuation_test::tight_off_events(4.0));
  const auto u = r.column("u.y"), y = r.column("lut.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], linear_ref(u[i], true), 1e-9) << "u = " << u[i];
  EXPECT_NEAR(y.front(), 3.0 + 4.0 * (0.5 - 0.0013),
              1e-9);  // u = -1.9987: slope -4 continued below -1.5
  ASSERT_EQ(r.events.size(), kBp.size());
  for (std::size_t b = 0; b < kBp.size(); ++b) EXPECT_NEAR(r.events[b].t - 2.0, kBp[b], 1e-8);
}

TEST(Lookup1D, NearestJumpsAtTheMidpoints) {
  const Result r = simulate(sine_through(table_params("nearest", "clip")),
                            continuation_test::tight_off_events(10.0));
  const auto y = r.column("lut.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_EQ(y[i], nearest_ref(2.0 * std::sin(r.t[i]))) << "t = " << r.t[i];
  const std::vector<double> mid{-1.0, -0.15, 0.6};
  expect_events_on(r, mid, 2.0);
  EXPECT_EQ(static_cast<int>(r.events.size()), crossings(mid, 2.0, 10.0));
}

TEST(Lookup1D, CubicIsTheNaturalSpline) {
  // Through (0, 0), (1, 1), (2, 0) the natural spline is 1.5 d - 0.5 d^3 with d = 1 - |u - 1|
  // (M = 0, -3, 0); clipped outside, or continued by the end tangents (slope 1.5 and -1.5).
  auto spline = [](double u) {
    const double d = 1.0 - std::fabs(u - 1.0);
    return 1.5 * d - 0.5 * d * d * d;
  };
  const Json p = {
      {"breakpoints", {0.0, 1.0, 2.0}}, {"table", {0.0, 1.0, 0.0}}, {"method", "cubic"}};
  for (const char* ex : {"clip", "linear"}) {
    Json q = p;
    q["extrapolation"] = ex;
    const Result r = simulate(ramp_through(q), continuation_test::tight_off_events(4.5));
    const auto u = r.column("u.y"), y = r.column("lut.y");
    const bool lin = std::string(ex) == "linear";
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      const double want = u[i] < 0   ? (lin ? 1.5 * u[i] : 0.0)
                          : u[i] > 2 ? (lin ? -1.5 * (u[i] - 2.0) : 0.0)
                                     : spline(u[i]);
      EXPECT_NEAR(y[i], want, 1e-12) << ex << ", u = " << u[i];
    }
    ASSERT_EQ(r.events.size(), 3u) << ex;
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(r.events[b].t - 2.0, b, 1e-8);
  }
}

TEST(Lookup1D, CubicSplineIsC2AtInteriorKnots) {
  // Four unequal segments: slope and curvature agree from both sides of every knot (one-sided
  // quadratic fits of the output at u = knot -+ h, 2h, 3h along u = t - 2; no output time on a
  // knot, where the solver stops for the event).
  const Json p = {{"breakpoints", {-1.5, -0.7, 0.0, 0.9, 1.6}},
                  {"table", {1.0, -0.5, 2.0, 0.3, 0.8}},
                  {"method", "cubic"}};
  const double h = 1e-4;
  for (double knot : {-0.7, 0.0, 0.9}) {
    SimOptions o = continuation_test::tight_off_events(4.0);
    o.output_times.clear();
    for (int k : {-3, -2, -1, 1, 2, 3}) o.output_times.push_back(knot + 2.0 + k * h);
    const auto y = simulate(ramp_through(p), o).column("lut.y");  // y[0..2]: -3h..-h
    const double left = (2.5 * y[2] - 4.0 * y[1] + 1.5 * y[0]) / h;
    const double right = -(2.5 * y[3] - 4.0 * y[4] + 1.5 * y[5]) / h;
    const double c_left = (y[0] - 2.0 * y[1] + y[2]) / (h * h);
    const double c_right = (y[3] - 2.0 * y[4] + y[5]) / (h * h);
    EXPECT_NEAR(left, right, 1e-5) << "knot " << knot;
    EXPECT_NEAR(c_left, c_right, 0.05) << "knot " << knot;
    EXPECT_GT(std::fabs(c_left), 1.0) << "knot " << knot;  // not trivially flat
  }
}

TEST(Lookup1D, ElementWiseWithWidth) {
  Diagram d;
  d.add("Constant", "c", {{"value", {-3.0, 0.0, 0.6, 5.0}}});
  Json p = table_params("linear", "clip");
  p["width"] = 4;
  d.add("Lookup1D", "lut", p);
  d.connect("c.y", "lut.u");
  SimOptions o;
  o.t_end = 1.0;
  const Result r = simulate(d, o);
  const std::vector<double> u{-3.0, 0.0, 0.6, 5.0};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(r.column("lut.y", k).back(), linear_ref(u[k], false), 1e-14);
}

TEST(Lookup1D, SnapshotContinuationMatchesTheWholeRun) {
  for (const char* method : {"linear", "nearest", "cubic"}) {
    const auto s = continuation_test::split_at(sine_through(table_params(method, "clip")),
                                               continuation_test::tight_off_events(6.0, 0.05), 2.3);
    EXPECT_LT(continuation_test::gap(s, "i.y"), 1e-9) << method;
    EXPECT_LT(continuation_test::gap(s, "lut.y"), 1e-9) << method;
  }
}

TEST(Lookup1D, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Lookup1D", "l", {{"table", {1.0, 2.0}}}), ParamError,
                   "block \"l\" (type Lookup1D)", "parameter \"breakpoints\": missing required");
  EXPECT_THROW_MSG(
      d.add("Lookup1D", "l", {{"breakpoints", {0.0, 1.0, 0.5}}, {"table", {1.0, 2.0, 3.0}}}),
      ParamError,
      "parameter \"breakpoints\": must be strictly increasing, but breakpoints[2] = "
      "0.5 follows breakpoints[1] = 1");
  EXPECT_THROW_MSG(d.add("Lookup1D", "l", {{"breakpoints", {0.0, 0.0}}, {"table", {1.0, 2.0}}}),
                   ParamError, "breakpoints[1] = 0 follows breakpoints[0] = 0");
  EXPECT_THROW_MSG(d.add("Lookup1D", "l", {{"breakpoints", {0.0}}, {"table", {1.0}}}), ParamError,
                   "must have at least 2 breakpoints, got 1");
  EXPECT_THROW_MSG(d.add("Lookup1D", "l", {{"breakpoints", {0.0, 1.0}}, {"table", {1.0}}}),
                   ParamError,
                   "parameter \"table\": must have as many elements as breakpoints (2), got 1");
  EXPECT_THROW_MSG(d.add("Lookup1D", "l", table_params("nearest", "linear")), ParamError,
                   "parameter \"extrapolation\": nearest interpolation is always clipped");
  EXPECT_THROW_MSG(d.add("Lookup1D", "l", table_params("spline", "clip")), ParamError,
                   "parameter \"method\"");
}

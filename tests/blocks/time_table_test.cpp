// TimeTable: exact values at breakpoints, linear interpolation between them, hold outside, each
// breakpoint a time event, the integral against the trapezoid rule, and parameter errors.
#include "blocksim/blocks/time_table.hpp"

#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const std::vector<double> kTime{0.0, 0.3, 1.0, 1.7, 2.0};
const std::vector<double> kValues{1.0, -2.0, 0.5, 0.5, 4.0};

// Independent reference: linear interpolation by search, held outside.
double table(double t) {
  if (t <= kTime.front()) return kValues.front();
  for (std::size_t i = 0; i + 1 < kTime.size(); ++i)
    if (t < kTime[i + 1]) {
      const double w = (t - kTime[i]) / (kTime[i + 1] - kTime[i]);
      return (1 - w) * kValues[i] + w * kValues[i + 1];
    }
  return kValues.back();
}

Diagram table_diagram() {
  Diagram d;
  d.add("TimeTable", "tt", {{"time", kTime}, {"values", kValues}});
  d.add("Integrator", "i");
  d.connect("tt.y", "i.u");
  return d;
}

}  // namespace

TEST(TimeTable, ExactAtBreakpointsAndLinearBetween) {
  SimOptions opt;
  opt.t_start = -0.5;
  opt.t_end = 3.0;
  opt.output_times = kTime;
  // Between the breakpoints (none of these is within rounding of one: an output time a few
  // ulps after an event time makes CVODE fail with CV_TOO_CLOSE, an engine issue).
  for (int i = -10; i <= 60; ++i) opt.output_times.push_back(0.05 * i + 0.01);
  const Result r = simulate(table_diagram(), opt);
  const auto y = r.column("tt.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(y[i], table(r.t[i]), 1e-14) << "t = " << r.t[i];
    for (std::size_t b = 0; b < kTime.size(); ++b)
      if (r.t[i] == kTime[b]) {
        EXPECT_EQ(y[i], kValues[b]) << "breakpoint " << b;
      }
  }
  EXPECT_EQ(y.front(), 1.0);  // held before time[0]
  EXPECT_EQ(y.back(), 4.0);   // held after time[n-1]
}

TEST(TimeTable, EveryBreakpointIsATimeEvent) {
  SimOptions opt;
  opt.t_start = -0.5;
  opt.t_end = 3.0;
  const Result r = simulate(table_diagram(), opt);
  ASSERT_EQ(r.events.size(), kTime.size());
  for (std::size_t i = 0; i < kTime.size(); ++i) {
    EXPECT_EQ(r.events[i].t, kTime[i]);
    EXPECT_EQ(r.events[i].block, "tt");
  }
}

TEST(TimeTable, IntegralMatchesTrapezoids) {
  // The integrand is piecewise linear, so the trapezoid rule on the breakpoints is exact.
  SimOptions opt;
  opt.t_end = 2.5;
  opt.output_times = kTime;
  opt.output_times.push_back(2.5);
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(table_diagram(), opt);
  const auto x = r.column("i.y");
  double area = 0.0;
  for (std::size_t i = 0; i < kTime.size(); ++i) {
    if (i > 0) area += 0.5 * (kValues[i] + kValues[i - 1]) * (kTime[i] - kTime[i - 1]);
    EXPECT_NEAR(x[i], area, 1e-9) << "t = " << kTime[i];
  }
  EXPECT_NEAR(x.back(), area + 0.5 * 4.0, 1e-9);
}

TEST(TimeTable, StartInsideTheTableAndSinglePoint) {
  SimOptions opt;
  opt.t_start = 1.0;  // exactly on a breakpoint: no event for it, segment 2 from the start
  opt.t_end = 2.0;
  opt.output_times = {1.0, 1.35, 2.0};
  const Result r = simulate(table_diagram(), opt);
  EXPECT_EQ(r.column("tt.y"), (std::vector<double>{0.5, 0.5, 4.0}));
  ASSERT_EQ(r.events.size(), 2u);  // 1.7 and 2.0
  EXPECT_EQ(r.events[0].t, 1.7);

  Diagram d;
  d.add("TimeTable", "one", {{"time", {5.0}}, {"values", {7.0}}});
  SimOptions o2;
  o2.t_end = 10.0;
  o2.output_step = 5.0;
  EXPECT_EQ(simulate(d, o2).column("one.y"), (std::vector<double>{7.0, 7.0, 7.0}));
}

TEST(TimeTable, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("TimeTable", "tt", {{"values", {1.0}}}), ParamError,
                   "block \"tt\" (type TimeTable)",
                   "parameter \"time\": missing required parameter");
  EXPECT_THROW_MSG(d.add("TimeTable", "tt", {{"time", {0.0, 1.0}}}), ParamError,
                   "parameter \"values\": missing required parameter");
  EXPECT_THROW_MSG(d.add("TimeTable", "tt", {{"time", {0.0, 1.0, 2.0}}, {"values", {1.0, 2.0}}}),
                   ParamError,
                   "parameter \"values\": must have as many elements as time (3), got 2");
  EXPECT_THROW_MSG(
      d.add("TimeTable", "tt", {{"time", {0.0, 1.0, 1.0}}, {"values", {1.0, 2.0, 3.0}}}),
      ParamError,
      "parameter \"time\": must be strictly increasing, but time[2] = 1 follows time[1] = 1",
      "Hint: a jump needs two breakpoints a short time apart");
  EXPECT_THROW_MSG(d.add("TimeTable", "tt", {{"time", Json::array()}, {"values", Json::array()}}),
                   ParamError, "parameter \"time\": must have at least one breakpoint");
  EXPECT_THROW_MSG(d.add("TimeTable", "tt", {{"time", {0.0, "inf"}}, {"values", {1.0, 2.0}}}),
                   ParamError, "parameter \"time[1]\": expected a number");
}

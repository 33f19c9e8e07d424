// Pulse: every edge an exact time event at phase_delay + k period (+ duty period), no drift over
// many periods, output levels between edges, the integral A * duty * period per period, the
// special duties 0 and 1, runs starting mid-train, and parameter errors.
#include "blocksim/blocks/pulse.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Pulse, EdgesAreExactTimeEventsWithoutDrift) {
  // 1000 periods of 0.1 s: edge k must be at 0.05 + k * 0.1 (+ 0.03) as computed from k, and
  // within 1e-12 of the exact decimal time (an accumulated sum drifts by ~1e-13 per period).
  const double period = 0.1, duty = 0.3, delay = 0.05;
  Diagram d;
  d.add("Pulse", "p",
        {{"amplitude", 2.0}, {"period", period}, {"duty", duty}, {"phase_delay", delay}});
  SimOptions opt;
  opt.t_end = 100.0;
  opt.output_step = 1.0;
  const Result r = simulate(d, opt);
  ASSERT_EQ(r.events.size(), 2000u);
  for (std::size_t n = 0; n < r.events.size(); ++n) {
    const double k = static_cast<double>(n / 2);
    const double rise = delay + k * period;
    EXPECT_EQ(r.events[n].t, n % 2 == 0 ? rise : rise + duty * period) << "edge " << n;
    const double exact = (50.0 + 100.0 * k + (n % 2 == 0 ? 0.0 : 30.0)) / 1000.0;
    EXPECT_NEAR(r.events[n].t, exact, 1e-12) << "edge " << n;
  }
  EXPECT_EQ(r.stats.time_events, 2000);
}

TEST(Pulse, LevelsBetweenEdgesAndRightContinuousAtEdges) {
  Diagram d;
  d.add("Pulse", "p", {{"amplitude", 3.0}, {"period", 1.0}, {"duty", 0.25}, {"phase_delay", 0.5}});
  SimOptions opt;
  opt.t_end = 3.0;
  opt.output_times = {0.0, 0.49, 0.5, 0.6, 0.75, 0.8, 1.49, 1.5, 1.74, 1.75, 2.9};
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.column("p.y"), (std::vector<double>{0, 0, 3, 3, 0, 0, 0, 3, 3, 0, 0}));
}

TEST(Pulse, IntegralIsAmplitudeTimesHighTimePerPeriod) {
  Diagram d;
  d.add("Pulse", "p", {{"amplitude", 2.0}, {"period", 0.2}, {"duty", 0.4}});
  d.add("Integrator", "i");
  d.connect("p.y", "i.u");
  SimOptions opt;
  opt.t_end = 10.0;
  opt.output_step = 0.2;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(d, opt);
  const auto x = r.column("i.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)  // at whole periods: k * 2 * 0.08
    EXPECT_NEAR(x[i], 0.16 * static_cast<double>(i), 1e-10) << "t = " << r.t[i];
}

TEST(Pulse, DutyZeroStaysLowAndDutyOneRisesOnce) {
  Diagram d;
  d.add("Pulse", "low", {{"duty", 0.0}});
  d.add("Pulse", "high", {{"duty", 1.0}, {"phase_delay", 0.5}});
  SimOptions opt;
  opt.t_end = 3.0;
  opt.output_step = 0.25;
  const Result r = simulate(d, opt);
  for (double y : r.column("low.y")) EXPECT_EQ(y, 0.0);
  const auto high = r.column("high.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) EXPECT_EQ(high[i], r.t[i] < 0.5 ? 0.0 : 1.0);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].t, 0.5);
}

TEST(Pulse, RunStartingMidTrainStartsInTheRightPhase) {
  // t_start = 1234.3 with period 1, duty 0.5: high until 1234.5, edges at every half second.
  Diagram d;
  d.add("Pulse", "p");
  SimOptions opt;
  opt.t_start = 1234.3;
  opt.t_end = 1235.6;
  opt.output_times = {1234.3, 1234.6, 1235.2, 1235.55};
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.column("p.y"), (std::vector<double>{1, 0, 1, 0}));
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0].t, 1234.0 + 0.5);
  EXPECT_EQ(r.events[1].t, 1235.0);
  EXPECT_EQ(r.events[2].t, 1235.0 + 0.5);
}

TEST(Pulse, EdgeCountAtATime) {
  Pulse::Params p;
  p.period = 0.1;
  p.duty = 0.5;
  p.phase_delay = 0.2;
  const Pulse pulse(p);
  EXPECT_EQ(pulse.edges_through(0.1), 0.0);
  EXPECT_EQ(pulse.edges_through(0.2), 1.0);  // the rising edge at 0.2 has passed
  EXPECT_EQ(pulse.edges_through(0.2 + 0.05), 2.0);
  for (int k = 0; k < 2000; ++k) {  // each edge time counts itself, never its neighbours
    const double n = static_cast<double>(k);
    EXPECT_EQ(pulse.edges_through(pulse.edge_time(n)), n + 1) << k;
    EXPECT_EQ(pulse.edges_through(std::nextafter(pulse.edge_time(n), 0.0)), n) << k;
  }
}

TEST(Pulse, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Pulse", "p", {{"period", 0.0}}), ParamError, "block \"p\" (type Pulse)",
                   "parameter \"period\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("Pulse", "p", {{"duty", 50.0}}), ParamError,
                   "parameter \"duty\": must be in [0, 1], got 50");
  EXPECT_THROW_MSG(d.add("Pulse", "p", {{"phase_delay", -1.0}}), ParamError,
                   "parameter \"phase_delay\": must be >= 0, got -1");
  Pulse::Params p;
  p.period = -1.0;
  EXPECT_THROW_MSG(Pulse{p}, ParamError, "parameter \"period\": must be > 0, got -1");
  p.period = 1.0;
  p.duty = 50.0;
  EXPECT_THROW_MSG(Pulse{p}, ParamError, "parameter \"duty\": must be in [0, 1], got 50",
                   "Hint: duty is a fraction of the period, not a percentage");
  p.duty = 0.5;
  p.phase_delay = -0.5;
  EXPECT_THROW_MSG(Pulse{p}, ParamError, "parameter \"phase_delay\": must be >= 0, got -0.5");
}

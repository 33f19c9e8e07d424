// Ramp: output against its closed form, the kink hit exactly as a time event, the integral
// against (slope / 2) (t - start)^2, a start time before t_start, and the parameter table.
#include "blocksim/blocks/ramp.hpp"

#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Ramp, OutputIsPiecewiseLinearWithTheKinkHitExactly) {
  Diagram d;
  d.add("Ramp", "r", {{"slope", 2.0}, {"start_time", 0.3}, {"initial_output", 1.0}});
  SimOptions opt;
  opt.t_end = 1.0;
  opt.log_steps = true;
  const Result r = simulate(d, opt);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].t, 0.3);
  EXPECT_EQ(r.events[0].what, "time event");
  bool hit = false;
  const auto y = r.column("r.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    hit = hit || r.t[i] == 0.3;
    const double exact = r.t[i] < 0.3 ? 1.0 : 1.0 + 2.0 * (r.t[i] - 0.3);
    EXPECT_NEAR(y[i], exact, 1e-15) << "t = " << r.t[i];
  }
  EXPECT_TRUE(hit) << "no logged step at exactly t = 0.3";
}

TEST(Ramp, IntegralMatchesClosedForm) {
  // int_0^t y = t for t < 1, then 1 + ... : y = 1 + 3 (t - 1) for t >= 1 with initial 1.
  Diagram d;
  d.add("Ramp", "r", {{"slope", 3.0}, {"start_time", 1.0}, {"initial_output", 1.0}});
  d.add("Integrator", "i");
  d.connect("r.y", "i.u");
  SimOptions opt;
  opt.t_end = 3.0;
  opt.output_step = 0.1;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(d, opt);
  const auto x = r.column("i.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    const double exact = t < 1.0 ? t : t + 1.5 * (t - 1.0) * (t - 1.0);
    EXPECT_NEAR(x[i], exact, 1e-9) << "t = " << t;
  }
}

TEST(Ramp, StartTimeBeforeTheRunIsAlreadyRamping) {
  Diagram d;
  d.add("Ramp", "r", {{"slope", -1.0}, {"start_time", 0.5}});
  SimOptions opt;
  opt.t_start = 2.0;
  opt.t_end = 3.0;
  opt.output_step = 0.5;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.column("r.y"), (std::vector<double>{-1.5, -2.0, -2.5}));
  EXPECT_TRUE(r.events.empty());
}

TEST(Ramp, DefaultsStartAtZeroWithSlopeOne) {
  Diagram d;
  d.add("Ramp", "r");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.5;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.column("r.y"), (std::vector<double>{0.0, 0.5, 1.0}));
}

TEST(Ramp, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Ramp", "r", {{"slop", 1.0}}), ParamError, "block \"r\" (type Ramp)",
                   "parameter \"slop\": unknown parameter", "did you mean \"slope\"?");
  EXPECT_THROW_MSG(d.add("Ramp", "r", {{"start_time", "inf"}}), ParamError,
                   "parameter \"start_time\": expected a number, got string \"inf\"");
}

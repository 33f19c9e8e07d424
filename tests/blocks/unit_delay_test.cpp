// UnitDelay: y[k] = u[k-1] exactly at the sample times, the initial value, a loop closed only
// through the delay (compiles, and matches y_k = 2 (1 - 0.5^k)), the same loop without the delay
// (an algebraic loop), a hold -> delay chain at one rate, and parameter errors.
#include "blocksim/blocks/unit_delay.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {
double hit(double offset, double period, int k) { return offset + static_cast<double>(k) * period; }
}  // namespace

TEST(UnitDelay, OutputIsTheInputOneSampleAgo) {
  Diagram d;
  d.add("Sine", "u");
  d.add("UnitDelay", "z", {{"sample_time", 0.1}, {"offset", 0.05}, {"initial", 5.0}});
  d.connect("u.y", "z.u");
  SimOptions opt;
  opt.t_end = 2.0;
  opt.output_times = {0.0};
  for (int k = 0; k < 19; ++k) {
    opt.output_times.push_back(hit(0.05, 0.1, k));
    opt.output_times.push_back(hit(0.05, 0.1, k) + 0.06);
  }
  const Result r = simulate(d, opt);
  const auto y = r.column("z.y");
  EXPECT_EQ(y[0], 5.0);  // before the first hit
  EXPECT_EQ(y[1], 5.0);  // first hit: the initial value comes out
  EXPECT_EQ(y[2], 5.0);
  for (int k = 1; k < 19; ++k) {
    const double prev = std::sin(hit(0.05, 0.1, k - 1));
    EXPECT_EQ(y[1 + 2 * k], prev) << "at hit " << k;
    EXPECT_EQ(y[2 + 2 * k], prev) << "after hit " << k;
  }
  EXPECT_TRUE(r.events.empty());
}

TEST(UnitDelay, BreaksAnAlgebraicLoop) {
  // u = 1 + 0.5 y, y[k] = u[k-1], y[0] = 0: y_k = 2 (1 - 0.5^k).
  auto loop = [](bool with_delay) {
    Diagram d;
    d.add("Constant", "one");
    d.add("Sum", "u");
    d.add("Gain", "half", {{"k", 0.5}});
    if (with_delay)
      d.add("UnitDelay", "z", {{"sample_time", 1.0}});
    else
      d.add("Gain", "z");
    d.connect("one.y", "u.u1");
    d.connect("half.y", "u.u2");
    d.connect("u.y", "z.u");
    d.connect("z.y", "half.u");
    return d;
  };
  EXPECT_THROW_MSG(Model{loop(false)}, DiagramError, "algebraic loop", "UnitDelay");
  SimOptions opt;
  opt.t_end = 10.0;
  opt.output_step = 0.5;
  const Result r = simulate(loop(true), opt);
  const auto y = r.column("z.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double k = std::floor(r.t[i]);
    EXPECT_NEAR(y[i], 2.0 * (1.0 - std::pow(0.5, k)), 1e-15) << "t = " << r.t[i];
  }
}

TEST(UnitDelay, HoldThenDelayAtOneRateIsOneSampleLate) {
  // ramp -> hold -> delay, both every 0.25 s: the delay shows the held value of the previous
  // hit, whichever block the engine samples first.
  for (bool delay_first : {false, true}) {
    Diagram d;
    d.add("Ramp", "u");
    if (delay_first) d.add("UnitDelay", "z", {{"sample_time", 0.25}, {"initial", -1.0}});
    d.add("ZeroOrderHold", "h", {{"sample_time", 0.25}});
    if (!delay_first) d.add("UnitDelay", "z", {{"sample_time", 0.25}, {"initial", -1.0}});
    d.connect("u.y", "h.u");
    d.connect("h.y", "z.u");
    SimOptions opt;
    opt.t_end = 2.0;
    opt.output_step = 0.125;
    const Result r = simulate(d, opt);
    const auto y = r.column("z.y");
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      const double k = std::floor(r.t[i] / 0.25);
      EXPECT_EQ(y[i], k < 1 ? -1.0 : 0.25 * (k - 1)) << "t = " << r.t[i];
    }
  }
}

TEST(UnitDelay, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("UnitDelay", "z"), ParamError, "block \"z\" (type UnitDelay)",
                   "parameter \"sample_time\": missing required parameter");
  EXPECT_THROW_MSG(d.add("UnitDelay", "z", {{"sample_time", -1.0}}), ParamError,
                   "parameter \"sample_time\": must be > 0, got -1");
  EXPECT_THROW_MSG(d.add("UnitDelay", "z", {{"sample_time", 1.0}, {"offset", -1.0}}), ParamError,
                   "parameter \"offset\": must be >= 0, got -1");
  UnitDelay::Params p;
  EXPECT_THROW_MSG(UnitDelay{p}, ParamError, "parameter \"sample_time\": must be > 0, got 0");
  p.sample_time = 0.5;
  p.offset = -2.0;
  EXPECT_THROW_MSG(UnitDelay{p}, ParamError, "parameter \"offset\": must be >= 0, got -2");
  p.offset = 0.0;
  p.width = 0;
  EXPECT_THROW_MSG(UnitDelay{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got 0");
}

// ZeroOrderHold: exact values at the sample times offset + k * sample_time and held between,
// the initial value before the first hit, chains of holds at the same rate (in either block
// order), a hold in a loop without delay, and parameter errors.
#include "blocksim/blocks/zero_order_hold.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// Hit times as the engine computes them: offset + k * period.
double hit(double offset, double period, int k) { return offset + static_cast<double>(k) * period; }

}  // namespace

TEST(ZeroOrderHold, ExactAtHitsAndHeldBetween) {
  Diagram d;
  d.add("Sine", "u");
  d.add("ZeroOrderHold", "zoh", {{"sample_time", 0.1}, {"offset", 0.05}, {"initial", 7.0}});
  d.connect("u.y", "zoh.u");
  SimOptions opt;
  opt.t_end = 2.0;
  opt.output_times = {0.0, 0.04};
  for (int k = 0; k < 19; ++k) {
    opt.output_times.push_back(hit(0.05, 0.1, k));
    opt.output_times.push_back(hit(0.05, 0.1, k) + 0.07);
  }
  const Result r = simulate(d, opt);
  const auto y = r.column("zoh.y");
  EXPECT_EQ(y[0], 7.0);
  EXPECT_EQ(y[1], 7.0);
  for (int k = 0; k < 19; ++k) {
    const double tk = hit(0.05, 0.1, k);
    EXPECT_EQ(r.t[2 + 2 * k], tk);
    EXPECT_EQ(y[2 + 2 * k], std::sin(tk)) << "at hit " << k;  // right-continuous: u(t_k)
    EXPECT_EQ(y[3 + 2 * k], std::sin(tk)) << "after hit " << k;
  }
  EXPECT_EQ(r.stats.sample_hits, 20);  // 0.05, 0.15, ..., 1.95
  EXPECT_TRUE(r.events.empty());       // no re-captures: u is continuous
}

TEST(ZeroOrderHold, OutputDoesNotFeedThroughBetweenHits) {
  Diagram d;
  const Block& b = d.add("ZeroOrderHold", "z", {{"sample_time", 1.0}});
  EXPECT_TRUE(b.outputs()[0].feedthrough.empty());
  ASSERT_EQ(b.sample_times().size(), 1u);
  EXPECT_EQ(b.sample_times()[0].period, 1.0);
}

TEST(ZeroOrderHold, ChainedHoldsAtTheSameRateSeeTheNewValue) {
  // first -> second at the same rate: second must equal first at every instant, whichever of
  // the two the engine samples first (block order differs between the two diagrams).
  for (bool second_first : {false, true}) {
    Diagram d;
    d.add("Ramp", "u");
    if (second_first) d.add("ZeroOrderHold", "second", {{"sample_time", 0.25}});
    d.add("ZeroOrderHold", "first", {{"sample_time", 0.25}});
    if (!second_first) d.add("ZeroOrderHold", "second", {{"sample_time", 0.25}});
    d.connect("u.y", "first.u");
    d.connect("first.y", "second.u");
    SimOptions opt;
    opt.t_end = 2.0;
    opt.output_step = 0.125;
    const Result r = simulate(d, opt);
    const auto y1 = r.column("first.y"), y2 = r.column("second.y");
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      const double held = 0.25 * std::floor(r.t[i] / 0.25);
      EXPECT_EQ(y1[i], held) << "t = " << r.t[i];
      EXPECT_EQ(y2[i], held) << "t = " << r.t[i] << (second_first ? " (second first)" : "");
    }
  }
}

TEST(ZeroOrderHold, HoldInALoopWithoutDelayStops) {
  // u = 1 - 2 y with y = hold(u): at a hit y = 1 - 2 y has no settling iteration.
  Diagram d;
  d.add("Constant", "one");
  d.add("Gain", "k", {{"k", 2.0}});
  d.add("Sum", "u", {{"signs", "+-"}});
  d.add("ZeroOrderHold", "zoh", {{"sample_time", 0.5}});
  d.connect("one.y", "u.u1");
  d.connect("k.y", "u.u2");
  d.connect("u.y", "zoh.u");
  d.connect("zoh.y", "k.u");
  SimOptions opt;
  opt.t_end = 1.0;
  EXPECT_THROW_MSG(simulate(d, opt), SolverError,
                   "ZeroOrderHold: the input still changes after 100 re-samplings at the hit at "
                   "t = 0",
                   "Hint: a sampled block that passes its input through at a hit",
                   "use a UnitDelay");
}

TEST(ZeroOrderHold, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("ZeroOrderHold", "z"), ParamError, "block \"z\" (type ZeroOrderHold)",
                   "parameter \"sample_time\": missing required parameter");
  EXPECT_THROW_MSG(d.add("ZeroOrderHold", "z", {{"sample_time", 0.0}}), ParamError,
                   "parameter \"sample_time\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("ZeroOrderHold", "z", {{"sample_time", 1.0}, {"offset", -0.5}}),
                   ParamError, "parameter \"offset\": must be >= 0, got -0.5");
  EXPECT_THROW_MSG(d.add("ZeroOrderHold", "z", {{"sample_time", 1.0}, {"width", 0}}), ParamError,
                   "parameter \"width\": must be in [1, 1e6], got 0");
  ZeroOrderHold::Params p;  // sample_time defaults to 0: invalid until set
  EXPECT_THROW_MSG(ZeroOrderHold{p}, ParamError, "parameter \"sample_time\": must be > 0, got 0");
  p.sample_time = 1.0;
  p.offset = kInfinity;
  EXPECT_THROW_MSG(ZeroOrderHold{p}, ParamError, "parameter \"offset\": must be >= 0, got inf");
  p.offset = 0.0;
  p.width = 0;
  EXPECT_THROW_MSG(ZeroOrderHold{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got 0");
}

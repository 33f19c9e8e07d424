// Zero crossings, time events, sample hits and the chattering guard. The engine orders the
// sample hits of one instant: every hit reads its inputs as they are after all hits of the
// instant, whatever the block order and without ordering code in the blocks (UnitDelay ->
// UnitDelay, UnitDelay -> ZeroOrderHold, ZeroOrderHold -> a custom block; a custom hold in a
// loop without delay stops).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "ball_block.hpp"
#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

using test_blocks::Ball;
using test_blocks::kG;

// x' = -m with an ideal relay m = sign(x) switched at x = 0: from x0 = 1 it reaches 0 at t = 1
// and then chatters (a sliding mode without boundary layer).
class Relay : public Block {
 public:
  Relay() {
    add_output("x", 1, Feedthrough::none());
    add_states({1.0});
    add_discrete_states({1.0});
    add_zero_crossing("switch");
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.x()[0]; }
  void calc_derivatives(const Context& ctx, double* dx) const override { dx[0] = -ctx.xd()[0]; }
  void calc_zero_crossings(const Context& ctx, double* g) const override { g[0] = ctx.x()[0]; }
  void on_zero_crossing(int, bool rising, EventContext& ctx) const override {
    ctx.xd_mut()[0] = rising ? 1.0 : -1.0;
  }
};

// Samples its input every `period` into a discrete state: a zero-order hold, or with
// `accumulate` a discrete accumulator (s += u). No code of its own for the order of hits.
class Sampler : public Block {
 public:
  explicit Sampler(double period, bool accumulate = false) : accumulate_(accumulate) {
    add_input("u");
    add_output("y", 1, Feedthrough::none());
    add_discrete_states({0.0});
    add_sample_time(period);
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.xd()[0]; }
  void on_sample_hit(int, EventContext& ctx) const override {
    double* s = ctx.xd_mut();
    s[0] = accumulate_ ? s[0] + ctx.in(0) : ctx.in(0);
  }

 private:
  bool accumulate_;
};

}  // namespace

TEST(Events, BouncingBallLocatesEveryBounce) {
  const double h0 = 10.0, e = 0.8;
  Diagram d;
  d.add_block("ball", std::make_shared<Ball>(h0, e), "Ball");
  SimOptions opt;
  opt.t_end = 10.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(d, opt);
  // Analytic bounce times: t1 = sqrt(2 h0 / g), then gaps 2 e^k v1 / g.
  const double v1 = std::sqrt(2 * kG * h0);
  double t = v1 / kG;
  std::size_t k = 0;
  for (; t < opt.t_end; ++k) {
    ASSERT_LT(k, r.events.size());
    EXPECT_NEAR(r.events[k].t, t, 1e-8) << "bounce " << k;
    t += 2 * std::pow(e, static_cast<double>(k + 1)) * v1 / kG;
  }
  EXPECT_EQ(r.events.size(), k);
  EXPECT_EQ(r.stats.zero_crossings, static_cast<long>(k));
  EXPECT_EQ(r.events[0].block, "ball");
}

TEST(Events, IdealRelayTripsTheChatteringGuardWithPartialResults) {
  Diagram d;
  d.add_block("relay", std::make_shared<Relay>(), "Relay");
  SimOptions opt;
  opt.t_end = 5.0;
  opt.output_step = 0.01;
  try {
    simulate(d, opt);
    FAIL() << "expected the chattering guard";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("chattering"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("relay: zero crossing \"switch\""), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("boundary layer"), std::string::npos) << e.what();
    ASSERT_TRUE(e.partial_result());
    EXPECT_FALSE(e.partial_result()->ok);
    EXPECT_EQ(e.partial_result()->t.size(), 101u);  // t = 0 .. 1 on the 0.01 grid
    EXPECT_NEAR(e.time(), 1.0, 1e-6);               // x reaches 0 at t = 1, then switches endlessly
  }
}

TEST(Events, StepTimeIsHitExactly) {
  Diagram d;
  d.add("Step", "s", {{"time", 0.3}, {"initial", 0.0}, {"final", 2.0}});
  d.add("Integrator", "i");
  d.connect("s.y", "i.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.log_steps = true;
  const Result r = simulate(d, opt);
  bool hit = false;
  for (double t : r.t) hit = hit || t == 0.3;
  EXPECT_TRUE(hit) << "no solver step ends at exactly t = 0.3";
  EXPECT_EQ(r.stats.time_events, 1);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double exact = r.t[i] < 0.3 ? 0.0 : 2.0 * (r.t[i] - 0.3);
    EXPECT_NEAR(r.column("i.y")[i], exact, 1e-12) << "t = " << r.t[i];
  }
  // Right-continuous logging: at t = 0.3 the step output already has its final value.
  EXPECT_DOUBLE_EQ(r.at("s.y", 0.3), 2.0);
}

TEST(Events, StepAtStartTimeIsOnFromTheStart) {
  Diagram d;
  d.add("Step", "s", {{"time", 0.0}});
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.5;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.column("s.y"), (std::vector<double>{1.0, 1.0, 1.0}));
}

TEST(Events, SampleHitsAtExactTimes) {
  // A ramp sampled every 0.1 s: the held value at t is 0.1 * floor(t / 0.1).
  Diagram d;
  d.add("Constant", "one");
  d.add("Integrator", "ramp");
  d.add_block("zoh", std::make_shared<Sampler>(0.1), "Sampler");
  d.connect("one.y", "ramp.u");
  d.connect("ramp.y", "zoh.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.025;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.stats.sample_hits, 11);  // t = 0, 0.1, ..., 1.0
  const auto y = r.column("zoh.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double held = 0.1 * std::floor(r.t[i] / 0.1 + 1e-9);
    EXPECT_NEAR(y[i], held, 1e-9) << "t = " << r.t[i];
  }
}

TEST(Events, ThresholdCrossingLocatedTo1e8) {
  // y = t^2 / 2 reaches 0.5 at t = 1.
  Diagram d;
  d.add("Constant", "one");
  d.add("Integrator", "v");
  d.add("Integrator", "y");
  d.add("HitCrossing", "hit", {{"level", 0.5}, {"direction", "rising"}});
  d.connect("one.y", "v.u");
  d.connect("v.y", "y.u");
  d.connect("y.y", "hit.u");
  SimOptions opt;
  opt.t_end = 2.0;
  const Result r = simulate(d, opt);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].t, 1.0, 1e-8);
  EXPECT_NEAR(r.column("hit.t_last").back(), 1.0, 1e-8);
  EXPECT_EQ(r.column("hit.count").back(), 1.0);
}

namespace {

constexpr double kT = 0.25;  // the common sample time of the SampleOrder tests

SimOptions sample_grid() {
  SimOptions opt;
  opt.t_end = 2.0;
  opt.output_step = kT / 2;
  return opt;
}

// k of the last hit at or before t.
double hits_before(double t) { return std::floor(t / kT); }

// Ramp u -> first -> second, with `second` added to the diagram before or after `first` (so the
// block order differs, and with it the order in which the engine first samples them).
Diagram ramp_chain(const std::function<void(Diagram&)>& add_first,
                   const std::function<void(Diagram&)>& add_second, bool second_first) {
  Diagram d;
  d.add("Ramp", "u");
  if (second_first) add_second(d);
  add_first(d);
  if (!second_first) add_second(d);
  d.connect("u.y", "first.u");
  d.connect("first.y", "second.u");
  return d;
}

}  // namespace

TEST(SampleOrder, ChainsAtOneRateReadTheSettledInputs) {
  using Add = std::function<void(Diagram&)>;
  auto unit_delay = [](const char* name, double initial) -> Add {
    return [=](Diagram& d) {
      d.add("UnitDelay", name, {{"sample_time", kT}, {"initial", initial}});
    };
  };
  auto hold = [](const char* name) -> Add {
    return [=](Diagram& d) {
      d.add("ZeroOrderHold", name, {{"sample_time", kT}, {"initial", 9.0}});
    };
  };
  const Add accumulator = [](Diagram& d) {
    d.add_block("second", std::make_shared<Sampler>(kT, true), "Accumulator");
  };
  struct Case {
    const char* what;
    Add first, second;
    double (*second_y)(double k);  // the second block's output from hit k on
  };
  const Case cases[] = {
      {"UnitDelay -> UnitDelay: two samples late", unit_delay("first", -1.0),
       unit_delay("second", -2.0),
       [](double k) { return k < 1   ? -2.0
                             : k < 2 ? -1.0
                                     : kT * (k - 2); }},
      {"UnitDelay -> ZeroOrderHold: the hold shows the delay's new output",
       unit_delay("first", -1.0), hold("second"),
       [](double k) { return k < 1 ? -1.0 : kT * (k - 1); }},
      {"ZeroOrderHold -> a block without ordering code: it adds the hold's new value u(t_k)",
       hold("first"), accumulator, [](double k) { return kT * k * (k + 1) / 2; }},
  };
  for (const Case& c : cases)
    for (bool second_first : {false, true}) {
      const Result r = simulate(ramp_chain(c.first, c.second, second_first), sample_grid());
      const auto y = r.column("second.y");
      for (std::size_t i = 0; i < r.t.size(); ++i)
        EXPECT_EQ(y[i], c.second_y(hits_before(r.t[i])))
            << c.what << (second_first ? " (second block first)" : "") << ", t = " << r.t[i];
      EXPECT_EQ(r.stats.sample_hits, 18) << c.what;  // 0, 0.25, ..., 2 each: a hit again is none
      EXPECT_EQ(r.stats.time_events, 0) << c.what;   // the blocks ask for no re-captures
      EXPECT_TRUE(r.events.empty()) << c.what;
    }
}

TEST(SampleOrder, CustomHoldInALoopWithoutDelayStops) {
  // u = 1 - 2 y with y = hold(u): no settled value at a hit.
  Diagram d;
  d.add("Constant", "one");
  d.add("Gain", "k", {{"k", 2.0}});
  d.add("Sum", "u", {{"signs", "+-"}});
  d.add_block("h", std::make_shared<Sampler>(kT), "Sampler");
  d.connect("one.y", "u.u1");
  d.connect("k.y", "u.u2");
  d.connect("u.y", "h.u");
  d.connect("h.y", "k.u");
  EXPECT_THROW_MSG(simulate(d, sample_grid()), SolverError, "block \"h\" (type Sampler)",
                   "Sampler: the input still changes after 100 re-samplings at the hit at t = 0",
                   "passes its input through at a hit", "use a UnitDelay");
}

// Between events, a run that logs a selection evaluates only the outputs the logged signals and
// the next event time need (ModelEval::eval_accepted_outputs); everything else waits for events.
// Logging a selection must give exactly the values logging everything gives.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

namespace blocksim {
namespace {

// Counts time events, each one period after the last, the period read from its input at the
// accepted points where the engine asks: next = t_last + u.
class Metronome : public Block {
 public:
  Metronome() {
    add_input("period");
    add_output("count", 1, Feedthrough::none());
    add_discrete_states({0.0, 0.0});  // t_last, count
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.xd()[1]; }
  double next_time_event(const Context& ctx) const override {
    return ctx.xd()[0] + ctx.input(0)[0];
  }
  void on_time_event(EventContext& ctx) const override {
    ctx.xd_mut()[0] = ctx.time();
    ctx.xd_mut()[1] += 1;
  }
};

// A sampled loop (a zero-order hold reading a gain of the plant, so its hits read an output
// the log does not need), a relay with modes, and a chain of lags that nothing logged reads.
Diagram mixed() {
  Diagram d;
  d.add("Step", "r", {{"time", 0.2}});
  d.add("Sum", "e", {{"signs", "+-"}});
  d.add("TransferFunction", "plant", {{"num", {1.0}}, {"den", {1.0, 1.0}}});
  d.add("Gain", "meas", {{"k", 2.0}});
  d.add("ZeroOrderHold", "zoh", {{"sample_time", 0.05}});
  d.add("Relay", "relay",
        {{"on_point", 0.1}, {"off_point", -0.1}, {"on_value", 1.0}, {"off_value", -1.0}});
  d.add("Gain", "kp", {{"k", 0.5}});
  d.connect("r.y", "e.u1");
  d.connect("zoh.y", "e.u2");
  d.connect("e.y", "relay.u");
  d.connect("relay.y", "kp.u");
  d.connect("kp.y", "plant.u");
  d.connect("plant.y", "meas.u");
  d.connect("meas.y", "zoh.u");
  std::string prev = "plant.y";
  for (int i = 0; i < 20; ++i) {
    const std::string lag = "lag" + std::to_string(i);
    d.add("TransferFunction", lag, {{"num", {1.0}}, {"den", {0.1, 1.0}}});
    d.connect(prev, lag + ".u");
    prev = lag + ".y";
  }
  return d;
}

TEST(AcceptedPoints, AnEventTimeThatDependsOnAnUnloggedSignalIsAskedWithItsCurrentValue) {
  // period = 0.3 - 0.1 t, through a gain and a sum nothing logs: between events the engine
  // must still compute them for the metronome's next event time. The event time moves earlier
  // as the period shrinks, into the step CVODE has already taken past the output time (that
  // once failed in CVodeSetStopTime: "tstop is behind current t").
  Diagram d;
  d.add("Clock", "t");
  d.add("Gain", "slope", {{"k", -0.1}});
  d.add("Constant", "c", {{"value", 0.3}});
  d.add("Sum", "period", {{"signs", "++"}});
  d.add_block("m", std::make_shared<Metronome>(), "Metronome");
  d.connect("t.y", "slope.u");
  d.connect("slope.y", "period.u1");
  d.connect("c.y", "period.u2");
  d.connect("period.y", "m.period");
  SimOptions o = tight_options(2.0, 0.01, 1e-8, 1e-10);
  const Result all = simulate(d, o);
  o.log = {"m.count"};
  const Result r = simulate(d, o);
  EXPECT_EQ(r.column("m.count"), all.column("m.count"));
  ASSERT_EQ(r.events.size(), all.events.size());
  for (std::size_t i = 0; i < r.events.size(); ++i) EXPECT_EQ(r.events[i].t, all.events[i].t);
  EXPECT_GE(all.stats.time_events, 10);
}

TEST(AcceptedPoints, LoggingASelectionGivesTheValuesLoggingEverythingGives) {
  SimOptions all = tight_options(3.0, 0.01, 1e-8, 1e-10);
  const Result everything = simulate(mixed(), all);
  for (const std::vector<std::string>& pick :
       {std::vector<std::string>{"plant.y"}, {"kp.y"}, {"lag19.y", "e.y"}}) {
    SimOptions o = all;
    o.log = pick;
    const Result r = simulate(mixed(), o);
    ASSERT_EQ(r.t, everything.t);
    for (const auto& name : pick) EXPECT_EQ(r.column(name), everything.column(name)) << name;
    EXPECT_EQ(r.stats.steps, everything.stats.steps);
    EXPECT_EQ(r.stats.sample_hits, everything.stats.sample_hits);
  }
}

}  // namespace
}  // namespace blocksim

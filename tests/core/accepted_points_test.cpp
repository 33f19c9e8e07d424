// Between events, a run that logs a selection evaluates only the outputs the logged signals, the
// next event time and the step hooks need (ModelEval::eval_accepted_outputs), also at output
// times inside a step; everything else waits for events. Logging a selection must give exactly
// the values logging everything gives. And SimOptions::log_final's values are those of the last
// row of a full log.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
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

// Logs, at every accepted step, its input and (when its hook says it reads it) its own output.
class Recorder : public Block {
 public:
  Recorder(std::vector<double>* seen, bool reads_output)
      : seen_(seen), reads_output_(reads_output) {
    add_input("u");
    add_output("twice", 1, Feedthrough::inputs({0}));
    request_step_hook(reads_output);
    declare_no_time_events();  // else the engine computes its inputs for next_time_event()
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = 2 * ctx.in(0); }
  void on_step_accepted(const Context& ctx, Work&) const override {
    seen_->push_back(ctx.in(0));
    seen_->push_back(reads_output_ ? ctx.output(0)[0] : 2 * ctx.in(0));
  }

 private:
  std::vector<double>* seen_;
  bool reads_output_;
};

TEST(AcceptedPoints, AStepHookSeesItsInputAndItsOwnOutputWhatEverIsLogged) {
  // One-step mode (hooks): a selection that reads neither the recorders nor their inputs.
  std::vector<double> seen_all, seen_pick;
  auto diagram = [](std::vector<double>* seen) {
    Diagram d = mixed();
    d.add_block("rec", std::make_shared<Recorder>(seen, true), "Recorder");
    d.connect("lag7.y", "rec.u");
    d.add("Gain", "g13", {{"k", 3.0}});  // read by the hook only (nothing integrates it)
    d.connect("lag13.y", "g13.u");
    d.add_block("rec_in", std::make_shared<Recorder>(seen, false), "Recorder");
    d.connect("g13.y", "rec_in.u");
    return d;
  };
  SimOptions o = tight_options(3.0, 0.01, 1e-8, 1e-10);
  const Result all = simulate(diagram(&seen_all), o);
  o.log = {"plant.y"};
  const Result pick = simulate(diagram(&seen_pick), o);
  EXPECT_EQ(pick.column("plant.y"), all.column("plant.y"));
  ASSERT_EQ(seen_pick.size(), seen_all.size());
  EXPECT_EQ(seen_pick, seen_all);
  for (std::size_t i = 0; i + 1 < seen_all.size(); i += 2) {
    ASSERT_EQ(seen_all[i + 1], 2 * seen_all[i]) << i;
  }
}

TEST(AcceptedPoints, EveryShippedDiagramLogsASelectionAsItLogsEverything) {
  // Each signal alone, against the same run logging everything: the diagrams with delays,
  // predictors and step metrics run in CVODE's one-step mode, the others in its normal mode.
  for (const std::string& file : shipped_diagrams()) {
    const DiagramFile f = load_diagram_file(file);
    SimOptions o = f.options;
    o.log.clear();
    const Result everything = simulate(f.diagram, o);
    for (std::size_t k = 0; k < everything.series.size(); k += 3) {  // a third of them
      const std::string& name = everything.series[k].name;
      o.log = {name};
      const Result r = simulate(f.diagram, o);
      ASSERT_EQ(r.t, everything.t) << file << " " << name;
      EXPECT_EQ(r.get(name).data, everything.series[k].data) << file << " " << name;
      EXPECT_EQ(r.stats.steps, everything.stats.steps) << file << " " << name;
    }
  }
}

TEST(AcceptedPoints, LogFinalRecordsTheLastValuesOfSignalsAndBlocks) {
  SimOptions o = tight_options(3.0, 0.01, 1e-8, 1e-10);
  const Result everything = simulate(mixed(), o);
  o.log = {"plant.y"};
  o.log_final = {"relay", "lag19.y", "plant.y"};
  const Result r = simulate(mixed(), o);
  EXPECT_EQ(r.column("plant.y"), everything.column("plant.y"));
  EXPECT_EQ(r.final_time, everything.t.back());
  ASSERT_EQ(r.final_values.size(), 3u);
  for (const auto& name : {"relay.y", "lag19.y", "plant.y"})
    EXPECT_EQ(r.final_value(name), everything.column(name).back()) << name;
  EXPECT_FALSE(r.has("lag19.y"));  // recorded at the end only
  EXPECT_THROW_MSG(r.final_value("kp.y"), DiagramError, "\"kp.y\" was not recorded at the end");

  o.log_final = {"relya"};
  EXPECT_THROW_MSG(simulate(mixed(), o), DiagramError, "cannot log \"relya\"", "relay");
}

TEST(AcceptedPoints, AnInterruptedRunRecordsItsFinalValuesAtItsLastAcceptedPoint) {
  SimOptions o = tight_options(3.0, 0.0, 1e-8, 1e-10);  // every step logged
  o.log = {"lag19.y"};
  o.log_final = {"lag19.y"};
  int polls = 0;
  o.interrupt = [&polls] { return ++polls > 40; };
  try {
    simulate(mixed(), o);
    FAIL() << "not interrupted";
  } catch (const Interrupted& e) {
    ASSERT_TRUE(e.partial_result());
    const Result& r = *e.partial_result();
    ASSERT_FALSE(r.t.empty());
    EXPECT_LT(r.final_time, 3.0);
    EXPECT_EQ(r.final_time, r.t.back());
    EXPECT_EQ(r.final_value("lag19.y"), r.column("lag19.y").back());
  }
}

}  // namespace
}  // namespace blocksim

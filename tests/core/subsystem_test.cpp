// Subsystems: flattened at compile, usable twice, errors naming the inner ports.
#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// First-order lag: y' = (u - y) / tau.
Diagram lag(double tau) {
  Diagram d;
  d.add("Inport", "u");
  d.add("Sum", "e", {{"signs", "+-"}});
  d.add("Gain", "k", {{"k", 1.0 / tau}});
  d.add("Integrator", "x");
  d.add("Outport", "y");
  d.connect("u.y", "e.u1");
  d.connect("x.y", "e.u2");
  d.connect("e.y", "k.u");
  d.connect("k.y", "x.u");
  d.connect("x.y", "y.u");
  return d;
}

}  // namespace

TEST(Subsystem, TwoLagsInSeriesMatchClosedForm) {
  Diagram d;
  d.add("Step", "r", {{"time", 0.0}});
  d.add_subsystem("lag1", lag(1.0));
  d.add_subsystem("lag2", lag(1.0));
  d.connect("r.y", "lag1.u");
  d.connect("lag1.y", "lag2.u");
  const Model m(d);
  EXPECT_EQ(m.num_states(), 2);
  EXPECT_GE(m.find_block("lag2/x"), 0);
  SimOptions opt;
  opt.t_end = 3.0;
  opt.output_step = 0.5;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.log = {"lag2/x.y"};
  const Result r = simulate(m, opt);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(r.column("lag2/x.y")[i], 1 - std::exp(-t) * (1 + t), 1e-8);  // 1/(s+1)^2
  }
}

TEST(Subsystem, NestedSubsystemFlattens) {
  Diagram mid;
  mid.add("Inport", "in");
  mid.add_subsystem("inner", lag(0.5));
  mid.add("Outport", "out");
  mid.connect("in.y", "inner.u");
  mid.connect("inner.y", "out.u");
  Diagram d;
  d.add("Constant", "c");
  d.add_subsystem("outer", mid);
  d.connect("c.y", "outer.in");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  EXPECT_NEAR(simulate(d, opt).column("outer/inner/x.y").back(), 1 - std::exp(-2.0), 1e-8);
}

TEST(Subsystem, UndrivenSubsystemInputNamesTheInnerPort) {
  Diagram d;
  d.add_subsystem("lag1", lag(1.0));
  EXPECT_THROW_MSG(Model m(d), DiagramError,
                   "input lag1/e.u1 is fed by Inport \"lag1/u\", which nothing drives");
  EXPECT_THROW_MSG(Model m(lag(1.0)), DiagramError, "input e.u1 is fed by Inport \"u\"",
                   "this diagram is a subsystem");
}

TEST(Subsystem, OutputsCanBeLoggedByTheirOwnNames) {
  Diagram d;
  d.add("Step", "r", {{"time", 0.0}});
  d.add_subsystem("lag1", lag(1.0));
  d.connect("r.y", "lag1.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.5;
  opt.log = {"lag1.y", "lag1/x.y"};
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.column("lag1.y"), r.column("lag1/x.y"));
}

TEST(Subsystem, WidthOfSubsystemPortsIsChecked) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, 2.0}}});
  d.add_subsystem("lag1", lag(1.0));
  EXPECT_THROW_MSG(d.connect("c.y", "lag1.u"), DiagramError, "width mismatch");
}

namespace {

// Controller subsystem: u = kp (r - y) + ki * integral(r - y).
Diagram pi_controller() {
  Diagram d;
  d.add("Inport", "r");
  d.add("Inport", "y");
  d.add("Sum", "e", {{"signs", "+-"}});
  d.add("Gain", "kp", {{"k", 4.0}});
  d.add("Gain", "ki", {{"k", 3.0}});
  d.add("Integrator", "i");
  d.add("Sum", "u_sum", {{"signs", "++"}});
  d.add("Outport", "u");
  d.connect("r.y", "e.u1");
  d.connect("y.y", "e.u2");
  d.connect("e.y", "kp.u");
  d.connect("e.y", "ki.u");
  d.connect("ki.y", "i.u");
  d.connect("kp.y", "u_sum.u1");
  d.connect("i.y", "u_sum.u2");
  d.connect("u_sum.y", "u.u");
  return d;
}

// A subsystem that is only a wire: u -> y.
Diagram pass_through() {
  Diagram d;
  d.add("Inport", "u");
  d.add("Outport", "y");
  d.connect("u.y", "y.u");
  return d;
}

// Plant subsystem: a lag, x' = (u - x) / 0.5, y = x.
Diagram plant() { return lag(0.5); }

SimOptions loop_options() {
  SimOptions opt;
  opt.t_end = 4.0;
  opt.output_step = 0.1;
  opt.rtol = 1e-9;
  opt.atol = 1e-12;
  return opt;
}

// The same loop with every block at the top level.
std::vector<double> flat_loop_output() {
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("Sum", "e", {{"signs", "+-"}});
  d.add("Gain", "kp", {{"k", 4.0}});
  d.add("Gain", "ki", {{"k", 3.0}});
  d.add("Integrator", "i");
  d.add("Sum", "u_sum", {{"signs", "++"}});
  d.add("Sum", "pe", {{"signs", "+-"}});
  d.add("Gain", "pk", {{"k", 2.0}});
  d.add("Integrator", "px");
  d.connect("ref.y", "e.u1");
  d.connect("px.y", "e.u2");
  d.connect("e.y", "kp.u");
  d.connect("e.y", "ki.u");
  d.connect("ki.y", "i.u");
  d.connect("kp.y", "u_sum.u1");
  d.connect("i.y", "u_sum.u2");
  d.connect("u_sum.y", "pe.u1");
  d.connect("px.y", "pe.u2");
  d.connect("pe.y", "pk.u");
  d.connect("pk.y", "px.u");
  SimOptions opt = loop_options();
  opt.log = {"px.y"};
  return simulate(d, opt).column("px.y");
}

}  // namespace

TEST(Subsystem, ControllerAndPlantSubsystemsInFeedbackMatchTheFlatLoop) {
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add_subsystem("ctrl", pi_controller());
  d.add_subsystem("plant", plant());
  d.connect("ref.y", "ctrl.r");
  d.connect("ctrl.u", "plant.u");
  d.connect("plant.y", "ctrl.y");
  SimOptions opt = loop_options();
  opt.log = {"plant.y"};
  const auto y = simulate(d, opt).column("plant.y");
  EXPECT_EQ(y, flat_loop_output());  // bit-identical: same blocks, same order of states
  // Closed loop (8s + 6) / (s^2 + 10s + 6): step response by partial fractions.
  const double p1 = -5 + std::sqrt(19.0), p2 = -5 - std::sqrt(19.0);
  const double t = 4.0;
  const double exact = 1 + (8 * p1 + 6) / (p1 * (p1 - p2)) * std::exp(p1 * t) +
                       (8 * p2 + 6) / (p2 * (p2 - p1)) * std::exp(p2 * t);
  EXPECT_NEAR(y.back(), exact, 1e-7);
}

TEST(Subsystem, FeedbackThroughNestedSubsystemsMatchesTheFlatLoop) {
  // The loop closed two levels down: top -> loop -> {ctrl, wrapped plant -> plant}.
  Diagram wrapped;
  wrapped.add("Inport", "u");
  wrapped.add_subsystem("inner", plant());
  wrapped.add("Outport", "y");
  wrapped.connect("u.y", "inner.u");
  wrapped.connect("inner.y", "y.u");
  Diagram loop;
  loop.add("Inport", "r");
  loop.add_subsystem("ctrl", pi_controller());
  loop.add_subsystem("plant", wrapped);
  loop.add("Outport", "y");
  loop.connect("r.y", "ctrl.r");
  loop.connect("ctrl.u", "plant.u");
  loop.connect("plant.y", "ctrl.y");
  loop.connect("plant.y", "y.u");
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add_subsystem("loop", loop);
  d.connect("ref.y", "loop.r");
  SimOptions opt = loop_options();
  opt.log = {"loop.y"};
  EXPECT_EQ(simulate(d, opt).column("loop.y"), flat_loop_output());
}

TEST(Subsystem, OutputFedBackToItsOwnInputThroughAnotherSubsystem) {
  // feed.y -> pass (a pure wire subsystem) -> feed.y_in: a feedback whose only dynamics are
  // inside `feed`; compiles because the integrator breaks the loop.
  Diagram feed;  // y' = r - y_in
  feed.add("Inport", "r");
  feed.add("Inport", "y_in");
  feed.add("Sum", "e", {{"signs", "+-"}});
  feed.add("Integrator", "x");
  feed.add("Outport", "y");
  feed.connect("r.y", "e.u1");
  feed.connect("y_in.y", "e.u2");
  feed.connect("e.y", "x.u");
  feed.connect("x.y", "y.u");
  const Diagram pass = pass_through();
  Diagram d;
  d.add("Constant", "c");
  d.add_subsystem("feed", feed);
  d.add_subsystem("pass", pass);
  d.connect("c.y", "feed.r");
  d.connect("feed.y", "pass.u");
  d.connect("pass.y", "feed.y_in");
  SimOptions opt;
  opt.t_end = 2.0;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  EXPECT_NEAR(simulate(d, opt).column("feed/x.y").back(), 1 - std::exp(-2.0), 1e-8);
}

TEST(Subsystem, WireLoopThroughSubsystemPortsIsAnErrorNotACrash) {
  const Diagram pass = pass_through();
  Diagram d;
  d.add_subsystem("a", pass);
  d.add_subsystem("b", pass);
  d.add("Gain", "g");
  d.connect("a.y", "b.u");
  d.connect("b.y", "a.u");
  d.connect("a.y", "g.u");
  EXPECT_THROW_MSG(Model m(d), DiagramError, "wired in a loop with no block");
}

TEST(Subsystem, AlgebraicLoopBetweenSubsystemsIsNamed) {
  Diagram gain;
  gain.add("Inport", "u");
  gain.add("Gain", "k", {{"k", 0.5}});
  gain.add("Outport", "y");
  gain.connect("u.y", "k.u");
  gain.connect("k.y", "y.u");
  Diagram d;
  d.add_subsystem("a", gain);
  d.add_subsystem("b", gain);
  d.connect("a.y", "b.u");
  d.connect("b.y", "a.u");
  EXPECT_THROW_MSG(Model m(d), DiagramError, "algebraic loop", "a/k.y", "b/k.u");
}

TEST(Subsystem, UndrivenOutportIsAnError) {
  Diagram inner;
  inner.add("Inport", "u");
  inner.add("Gain", "k");
  inner.add("Outport", "y");
  inner.add("Outport", "z");
  inner.connect("u.y", "k.u");
  inner.connect("k.y", "y.u");
  Diagram d;
  d.add("Constant", "c");
  d.add_subsystem("s", inner);
  d.connect("c.y", "s.u");
  EXPECT_THROW_MSG(Model m(d), DiagramError, "Outport \"s/z\" is not driven");
}

TEST(Subsystem, NestingDeeperThanTheLimitIsRefused) {
  Diagram d;
  d.add("Constant", "c");
  for (int i = 0; i < kMaxSubsystemDepth; ++i) {
    Diagram outer;
    outer.add_subsystem("s", d);
    d = outer;
  }
  EXPECT_EQ(d.depth(), kMaxSubsystemDepth);
  Diagram deeper;
  EXPECT_THROW_MSG(deeper.add_subsystem("s", d), DiagramError, "nested deeper than 32");
}

TEST(Subsystem, WideFanOutAndLongChainsCompileInLinearTime) {
  // 100,000 connections from one output, and 2,000 pass-through subsystems in a row.
  Diagram d;
  d.add("Constant", "c");
  for (int i = 0; i < 100000; ++i) {
    d.add("Gain", "t" + std::to_string(i));
    d.connect("c.y", "t" + std::to_string(i) + ".u");
  }
  const Diagram pass = pass_through();
  std::string prev = "c.y";
  for (int i = 0; i < 2000; ++i) {
    const std::string name = "p" + std::to_string(i);
    d.add_subsystem(name, pass);
    d.connect(prev, name + ".u");
    prev = name + ".y";
  }
  d.add("Gain", "end");
  d.connect(prev, "end.u");
  const Model m(d);
  EXPECT_EQ(m.blocks().size(), 100002u);
}

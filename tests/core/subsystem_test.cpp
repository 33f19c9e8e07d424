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

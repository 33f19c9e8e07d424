// Every user-facing topology and parameter error, matched by its message.
#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(DiagramErrors, UnknownBlockTypeSuggestsTheClosest) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Integrater", "i"), DiagramError, "block \"i\" (type Integrater)",
                   "unknown block type \"Integrater\"", "did you mean \"Integrator\"?");
}

TEST(DiagramErrors, DuplicateAndInvalidNames) {
  Diagram d;
  d.add("Gain", "g");
  EXPECT_THROW_MSG(d.add("Gain", "g"), DiagramError, "duplicate block name \"g\"");
  EXPECT_THROW_MSG(d.add("Gain", "a.b"), DiagramError, "invalid block name \"a.b\"");
  EXPECT_THROW_MSG(d.add("Gain", ""), DiagramError, "invalid block name");
}

TEST(DiagramErrors, UnknownBlockAndPort) {
  Diagram d;
  d.add("Gain", "g");
  d.add("Sum", "s");
  EXPECT_THROW_MSG(d.connect("gg.y", "s.u1"), DiagramError, "unknown block \"gg\"",
                   "did you mean \"g\"?");
  EXPECT_THROW_MSG(d.connect("g.out", "s.u1"), DiagramError,
                   "block \"g\" (type Gain): no output port \"out\"");
  EXPECT_THROW_MSG(d.connect("g.y", "s.u3"), DiagramError,
                   "block \"s\" (type Sum): no input port \"u3\"",
                   "did you mean \"u1\" or \"u2\"?");
  EXPECT_THROW_MSG(d.connect("g.y", "s"), DiagramError, "has 2 input ports, name one");
}

TEST(DiagramErrors, InputDrivenTwice) {
  Diagram d;
  d.add("Constant", "a");
  d.add("Constant", "b");
  d.add("Gain", "g");
  d.connect("a.y", "g.u");
  EXPECT_THROW_MSG(d.connect("b.y", "g.u"), DiagramError,
                   "input g.u is driven twice: by a.y and by b.y", "add a Sum");
}

TEST(DiagramErrors, WidthMismatch) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, 2.0}}});
  d.add("Gain", "g");
  EXPECT_THROW_MSG(d.connect("c.y", "g.u"), DiagramError,
                   "width mismatch connecting c.y (width 2) to g.u (width 1)");
}

TEST(DiagramErrors, UnconnectedInputAtCompile) {
  Diagram d;
  d.add("Gain", "g");
  EXPECT_THROW_MSG(Model m(d), DiagramError, "input g.u is not connected");
}

TEST(DiagramErrors, AlgebraicLoopListsItsPorts) {
  Diagram d;
  d.add("Constant", "r");
  d.add("Sum", "sum", {{"signs", "+-"}});
  d.add("Gain", "gain", {{"k", 2.0}});
  d.connect("r.y", "sum.u1");
  d.connect("sum.y", "gain.u");
  d.connect("gain.y", "sum.u2");
  EXPECT_THROW_MSG(Model m(d), DiagramError, "algebraic loop: ", "sum.y -> gain.u",
                   "gain.y -> sum.u2", "break the loop");
}

TEST(DiagramErrors, SameLoopBrokenByAnIntegratorCompiles) {
  Diagram d;
  d.add("Constant", "r");
  d.add("Sum", "sum", {{"signs", "+-"}});
  d.add("Gain", "gain", {{"k", 2.0}});
  d.add("Integrator", "int");
  d.connect("r.y", "sum.u1");
  d.connect("sum.y", "gain.u");
  d.connect("gain.y", "int.u");
  d.connect("int.y", "sum.u2");
  const Model m(d);
  EXPECT_EQ(m.num_states(), 1);
  // x' = 2 (1 - x): x(1) = 1 - exp(-2)
  SimOptions opt;
  opt.t_end = 1.0;
  opt.rtol = 1e-9;
  opt.atol = 1e-12;
  EXPECT_NEAR(simulate(m, opt).column("int.y").back(), 1 - std::exp(-2.0), 1e-8);
}

TEST(DiagramErrors, NoFalseLoopThroughNonFeedthroughPorts) {
  // The HitCrossing's outputs do not read its input: a loop through them is not algebraic.
  Diagram d;
  d.add("Sum", "s", {{"signs", "++"}});
  d.add("Constant", "c");
  d.add("HitCrossing", "h");
  d.connect("c.y", "s.u1");
  d.connect("h.count", "s.u2");
  d.connect("s.y", "h.u");
  EXPECT_NO_THROW(Model m(d));
}

TEST(ParamErrors, UnknownParameterSuggestsTheClosest) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Gain", "g", {{"kk", 2.0}}), ParamError,
                   "block \"g\" (type Gain): parameter \"kk\": unknown parameter",
                   "did you mean \"k\"?");
}

TEST(ParamErrors, WrongKindAndRange) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Gain", "g", {{"k", "two"}}), ParamError,
                   "parameter \"k\": expected a matrix (array of rows), got string \"two\"");
  EXPECT_THROW_MSG(d.add("Gain", "g", {{"width", 0}}), ParamError,
                   "parameter \"width\": must be in [1, 1e6], got 0");
  EXPECT_THROW_MSG(d.add("Gain", "g", {{"width", 1.5}}), ParamError,
                   "parameter \"width\": expected an integer, got 1.5");
  EXPECT_THROW_MSG(d.add("Sum", "s", {{"signs", "+*"}}), ParamError,
                   "parameter \"signs\": unexpected character '*'");
  EXPECT_THROW_MSG(d.add("Step", "s", {{"time", true}}), ParamError,
                   "parameter \"time\": expected a number, got boolean");
  EXPECT_THROW_MSG(d.add("Gain", "g", {{"k", {{1.0, 2.0}, {3.0}}}}), ParamError,
                   "parameter \"k\": rows must all be arrays of 2 numbers");
  EXPECT_THROW_MSG(d.add("HitCrossing", "h", {{"direction", "rsing"}}), ParamError,
                   "parameter \"direction\": must be one of rising, falling, either",
                   "did you mean \"rising\"?");
  EXPECT_THROW_MSG(d.add("Gain", "g", 3.0), ParamError, "parameters must be an object");
}

TEST(SimOptionsErrors, BadOptionsAreParamErrors) {
  Diagram d;
  d.add("Constant", "c");
  SimOptions opt;
  opt.t_end = -1;
  EXPECT_THROW_MSG(simulate(d, opt), ParamError, "parameter \"t_end\": must be > t_start");
  opt = SimOptions{};
  opt.rtol = 0;
  EXPECT_THROW_MSG(simulate(d, opt), ParamError, "parameter \"rtol\"");
  opt = SimOptions{};
  opt.log = {"c.yy"};
  EXPECT_THROW_MSG(simulate(d, opt), DiagramError, "cannot log \"c.yy\": no such signal",
                   "did you mean \"c.y\"?");
}

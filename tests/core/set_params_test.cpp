// Diagram::set_params: one block re-created in place, its connections checked again.
#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

namespace blocksim {
namespace {

Diagram gain_loop() {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0}}});
  d.add("Gain", "k", {{"k", 2.0}});
  d.add("Integrator", "i");
  d.connect("c.y", "k.u");
  d.connect("k.y", "i.u");
  return d;
}

TEST(SetParams, ReplacesTheBlockAndKeepsItsConnections) {
  Diagram d = gain_loop();
  d.set_params("k", {{"k", 3.0}});
  EXPECT_EQ(d.entry("k").params["k"], Json::array({Json::array({3.0})}));  // a matrix
  EXPECT_EQ(d.connections().size(), 2u);
  SimOptions o;
  o.t_end = 1;
  o.output_step = 0.5;
  EXPECT_NEAR(simulate(d, o).column("i.y").back(), 3.0, 1e-9);  // integral of 3 over [0, 1]
}

TEST(SetParams, BadChangesLeaveTheDiagramUnchanged) {
  Diagram d = gain_loop();
  EXPECT_THROW_MSG(d.set_params("k", {{"k", {1.0, 2.0}}}), DiagramError,
                   "width mismatch connecting c.y (width 1) to k.u (width 2)");
  EXPECT_THROW_MSG(d.set_params("k", {{"kk", 1.0}}), ParamError, "block \"k\" (type Gain)",
                   "did you mean \"k\"?");
  EXPECT_THROW_MSG(d.set_params("kx", {{"k", 1.0}}), DiagramError, "unknown block \"kx\"");
  EXPECT_EQ(d.entry("k").params["k"], Json::array({Json::array({2.0})}));
  EXPECT_EQ(d.entry("k").block->inputs()[0].width, 1);

  Diagram s;
  s.add("Constant", "a");
  s.add("Constant", "b");
  s.add("Sum", "sum", {{"signs", "++"}});
  s.connect("a.y", "sum.u1");
  s.connect("b.y", "sum.u2");
  EXPECT_THROW_MSG(s.set_params("sum", {{"signs", "+"}}), DiagramError,
                   "remove input port \"u2\", which is connected");
  s.set_params("sum", {{"signs", "+-+"}});  // a third, unconnected input is fine
  EXPECT_EQ(s.entry("sum").block->inputs().size(), 3u);
  EXPECT_EQ(s.driver_of({"sum", 2}), nullptr);
}

TEST(SetParams, OnlyBlocksAddedByTypeName) {
  Diagram d = gain_loop();
  d.add_block("obj", d.entry("k").block);
  EXPECT_THROW_MSG(d.set_params("obj", {{"k", 1.0}}), DiagramError,
                   "parameters can only be set on blocks added by type name");
  Diagram outer;
  Diagram inner;
  inner.add("Inport", "in");
  outer.add_subsystem("sub", inner);
  EXPECT_THROW_MSG(outer.set_params("sub", {{"k", 1.0}}), DiagramError, "added by type name");
}

}  // namespace
}  // namespace blocksim

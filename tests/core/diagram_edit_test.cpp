// Diagram::remove and Diagram::disconnect: editing a built diagram keeps every lookup right.
#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

namespace blocksim {
namespace {

// c -> k -> i, plus a second constant d feeding a Sum with c.
Diagram chain() {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0}}});
  d.add("Gain", "k", {{"k", 2.0}});
  d.add("Integrator", "i");
  d.add("Constant", "d", {{"value", {5.0}}});
  d.add("Sum", "sum", {{"signs", "++"}});
  d.connect("c.y", "k.u");
  d.connect("k.y", "i.u");
  d.connect("c.y", "sum.u1");
  d.connect("d.y", "sum.u2");
  return d;
}

std::vector<std::string> names(const Diagram& d) {
  std::vector<std::string> out;
  for (const auto& e : d.entries()) out.push_back(e.name);
  return out;
}

TEST(DiagramEdit, RemoveDropsTheBlockAndItsConnections) {
  Diagram d = chain();
  d.remove("k");
  EXPECT_EQ(names(d), (std::vector<std::string>{"c", "i", "d", "sum"}));
  ASSERT_EQ(d.connections().size(), 2u);  // c -> sum.u1 and d -> sum.u2 are left
  EXPECT_EQ(d.port_name(d.connections()[0].to, false), "sum.u1");
  EXPECT_EQ(d.port_name(d.connections()[1].to, false), "sum.u2");
  EXPECT_FALSE(d.has_block("k"));
  EXPECT_EQ(d.entry_index("sum"), 3);
  // The lookups were rebuilt: sum's inputs are still driven, i's no longer.
  ASSERT_NE(d.driver_of({"sum", 1}), nullptr);
  EXPECT_EQ(d.port_name(d.driver_of({"sum", 1})->from, true), "d.y");
  EXPECT_EQ(d.driver_of({"i", 0}), nullptr);
  // The name is free again, and the rewired diagram runs: i integrates 3 instead of 2.
  d.add("Gain", "k", {{"k", 3.0}});
  d.connect("c.y", "k.u");
  d.connect("k.y", "i.u");
  SimOptions o;
  o.t_end = 1;
  o.output_step = 0.5;
  EXPECT_NEAR(simulate(d, o).column("i.y").back(), 3.0, 1e-9);
}

TEST(DiagramEdit, RemoveUnknownBlockSuggests) {
  Diagram d = chain();
  EXPECT_THROW_MSG(d.remove("sun"), DiagramError, "unknown block \"sun\"", "did you mean \"sum\"?");
  EXPECT_EQ(d.entries().size(), 5u);
  EXPECT_EQ(d.connections().size(), 4u);
}

TEST(DiagramEdit, RemovingAnInportRenumbersTheSubsystemPorts) {
  Diagram d;
  d.add("Inport", "a");
  d.add("Inport", "b");
  d.add("Outport", "y");
  d.connect("b.y", "y.u");
  d.remove("a");
  ASSERT_EQ(d.inports(), std::vector<std::string>{"b"});
  EXPECT_EQ(d.port_position("b"), 0);
  EXPECT_EQ(d.port_position("y"), 0);
  EXPECT_EQ(d.port_position("a"), -1);
}

TEST(DiagramEdit, DisconnectByInput) {
  Diagram d = chain();
  EXPECT_EQ(d.disconnect("sum.u1"), "c.y");
  ASSERT_EQ(d.connections().size(), 3u);
  EXPECT_EQ(d.driver_of({"sum", 0}), nullptr);
  ASSERT_NE(d.driver_of({"sum", 1}), nullptr);  // a later connection, its index moved
  EXPECT_EQ(d.port_name(d.driver_of({"sum", 1})->from, true), "d.y");
  d.connect("d.y", "sum.u1");  // the input is free again
  EXPECT_EQ(d.port_name(d.driver_of({"sum", 0})->from, true), "d.y");
  EXPECT_THROW_MSG(d.disconnect("k.u2"), DiagramError, "no input port \"u2\"");
}

TEST(DiagramEdit, DisconnectErrorsSayWhatIsConnected) {
  Diagram d = chain();
  d.disconnect("k.u");
  EXPECT_THROW_MSG(d.disconnect("k.u"), DiagramError, "input k.u is not connected",
                   "connected inputs of k: none");
  EXPECT_THROW_MSG(d.disconnect("d.y", "sum.u1"), DiagramError, "no connection d.y -> sum.u1",
                   "sum.u1 is driven by c.y");
  EXPECT_EQ(d.connections().size(), 3u);
  d.disconnect("c.y", "sum.u1");
  EXPECT_EQ(d.connections().size(), 2u);
  EXPECT_THROW_MSG(d.disconnect("c.y", "sum.u1"), DiagramError, "sum.u1 is not connected");
}

TEST(DiagramEdit, RemovingManyBlocksAtOnceKeepsTheRestAndTheirConnections) {
  // A chain c -> g0 -> g1 -> ... -> g999; every odd gain removed in one call.
  Diagram d;
  d.add("Constant", "c");
  std::vector<std::string> odd;
  std::string prev = "c.y";
  for (int i = 0; i < 1000; ++i) {
    const std::string g = "g" + std::to_string(i);
    d.add("Gain", g);
    d.connect(prev, g + ".u");
    prev = g + ".y";
    if (i % 2) odd.push_back(g);
  }
  d.remove(odd);
  ASSERT_EQ(d.entries().size(), 501u);
  EXPECT_EQ(d.entries()[1].name, "g0");
  EXPECT_EQ(d.entries()[2].name, "g2");
  EXPECT_EQ(d.connections().size(), 1u);  // only c -> g0 had no removed end
  EXPECT_NE(d.driver_of({"g0", 0}), nullptr);
  EXPECT_EQ(d.driver_of({"g2", 0}), nullptr);
  d.connect("g0.y", "g2.u");  // the indexes are right: a new connection finds both
  EXPECT_EQ(d.driver_of({"g2", 0})->from.block, "g0");
}

TEST(DiagramEdit, AnUnknownNameAmongManyRemovesNothing) {
  Diagram d;
  d.add("Constant", "a");
  d.add("Constant", "b");
  EXPECT_THROW_MSG(d.remove(std::vector<std::string>{"a", "bb"}), DiagramError,
                   "unknown block \"bb\"");
  EXPECT_EQ(d.entries().size(), 2u);
}

}  // namespace
}  // namespace blocksim

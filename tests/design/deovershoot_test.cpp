// deovershoot (design/include/blocksim/design/deovershoot.hpp):
// - on the mass-spring-damper PID loop: overshoot below 0.5 % and a 2 % settling time no longer
//   than the PID's, checked on the returned diagram independently of StepInfo; it loads from a
//   file;
// - a loop with a C++ plugin block: the new diagram shares it, lists the plugin and saves;
// - subsystems stay subsystems (the new diagram saves); a block added as an object is shared and
//   the new diagram runs, but cannot be saved;
// - parameter errors, matched by message.
#include "blocksim/design/deovershoot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "blocksim/diagram_file.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/simulator.hpp"
#include "design/design_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace blocksim::design_test;

TEST(Deovershoot, DeovershootMassSpringDamper) {
  const DiagramFile f = load_diagram_file(kMsd);
  DeovershootReport rep;
  const Json doc = diagram_file_to_json(deovershoot(f, "ref", "plant.y", {}, &rep));

  // The report: before (the PID alone) overshoots, after does not and is no slower.
  EXPECT_GT(rep.before.overshoot, 0.1);
  EXPECT_LT(rep.after.overshoot, 0.005);
  EXPECT_LE(rep.after.settling_2, rep.before.settling_2);
  EXPECT_TRUE(rep.after.settled_2);
  EXPECT_EQ(rep.loop_input, "pid.r");
  EXPECT_EQ(rep.smc_block, "smc");
  const SecondOrderModel eq3 = identify_from_overshoot(rep.before.overshoot, rep.before.t_peak);
  EXPECT_DOUBLE_EQ(rep.model.w_n, eq3.w_n);
  EXPECT_DOUBLE_EQ(rep.design.lambda, std::log(50.0) / (0.8 * rep.before.settling_2));
  ASSERT_TRUE(rep.fit.has_value());
  EXPECT_TRUE(rep.fit->converged);

  // The new diagram: ref -> smc -> pid.r, plant.y -> smc.y.
  std::set<std::pair<std::string, std::string>> conns;
  for (const auto& c : doc["connections"])
    conns.insert({c[0].get<std::string>(), c[1].get<std::string>()});
  EXPECT_TRUE(conns.count({"ref.y", "smc.y_ref"}));
  EXPECT_TRUE(conns.count({"smc.u", "pid.r"}));
  EXPECT_TRUE(conns.count({"plant.y", "smc.y"}));
  EXPECT_FALSE(conns.count({"ref.y", "pid.r"}));

  // Independently of StepInfo: written to a file, loaded as `blocksim validate` does, and
  // simulated on a 1 ms grid.
  const std::string path = testing::TempDir() + "/deovershoot_msd.json";
  {
    std::ofstream out(path);
    out << doc.dump(2) << "\n";
  }
  DiagramFile g = load_diagram_file(path);
  std::remove(path.c_str());
  g.options.output_step = 1e-3;
  const Result r = simulate(g.diagram, g.options);
  const auto y = r.column("plant.y");
  const double y_max = *std::max_element(y.begin(), y.end());
  EXPECT_LT((y_max - 0.1) / 0.1, 0.005);
  Result pid_run;
  DiagramFile f1 = f;
  f1.options.output_step = 1e-3;
  pid_run = simulate(f1.diagram, f1.options);
  EXPECT_LE(sampled_settling(r.t, y, 0.1, 0.1, 0.5),
            sampled_settling(pid_run.t, pid_run.column("plant.y"), 0.1, 0.1, 0.5));
}

TEST(Deovershoot, DeovershootErrors) {
  const DiagramFile f = load_diagram_file(kMsd);
  EXPECT_THROW_MSG(deovershoot(f, "pid", "plant.y"), ParamError, "\"reference\"",
                   "block \"pid\" is a PID, not a Step");
  EXPECT_THROW_MSG(deovershoot(f, "nope", "plant.y"), DiagramError, "nope");
  EXPECT_THROW_MSG(deovershoot(f, "ref", "plant.q"), DiagramError, "plant");
  DeovershootOptions o;
  o.loop_input = "pid.y";
  EXPECT_THROW_MSG(deovershoot(f, "ref", "plant.y", o), ParamError, "\"loop_input\"",
                   "\"pid.y\" is not driven by \"ref.y\"", "it drives: pid.r");
  o = {};
  o.settling_ratio = 0;
  EXPECT_THROW_MSG(deovershoot(f, "ref", "plant.y", o), ParamError, "\"settling_ratio\"");

  // A loop that does not overshoot: nothing to remove.
  const Json lag = {{"version", 1},
                    {"blocks",
                     {{{"name", "ref"}, {"type", "Step"}, {"params", {{"time", 0.0}}}},
                      {{"name", "lag"},
                       {"type", "TransferFunction"},
                       {"params", {{"num", {1}}, {"den", {0.1, 1}}}}}}},
                    {"connections", Json::array({Json::array({"ref.y", "lag.u"})})},
                    {"simulation", {{"t_end", 1.0}}}};
  EXPECT_THROW_MSG(deovershoot(load_diagram_json(lag, "<lag>"), "ref", "lag.y"), ParamError,
                   "\"output\"", "does not overshoot 1");
}

TEST(Deovershoot, APluginBlockInTheLoop) {
  // The mass-spring-damper loop with the plant's input gain moved into the test plugin's
  // TestDoubler (y = 2 u, plant gain halved): the same loop, through a plugin block.
  load_plugin(TEST_GOOD_PLUGIN);
  DiagramFile f;
  f.diagram.add("Step", "ref", {{"time", 0.5}, {"final", 0.1}});
  f.diagram.add("PID", "pid",
                {{"kp", 32.0}, {"ki", 36.0}, {"kd", 9.2}, {"n", 100}, {"b", 1}, {"c", 0}});
  f.diagram.add("TestDoubler", "dbl");
  f.diagram.add("TransferFunction", "plant", {{"num", {0.5}}, {"den", {1.0, 0.4, 4.0}}});
  f.diagram.connect("ref.y", "pid.r");
  f.diagram.connect("plant.y", "pid.y");
  f.diagram.connect("pid.u", "dbl.u");
  f.diagram.connect("dbl.y", "plant.u");
  f.options = run_options(6, 0.01, 1e-8, 1e-10);
  f.plugins = {TEST_GOOD_PLUGIN};
  DeovershootReport rep;
  const DiagramFile g = deovershoot(f, "ref", "plant.y", {}, &rep);
  EXPECT_GT(rep.before.overshoot, 0.1);
  EXPECT_LT(rep.after.overshoot, 0.005);
  EXPECT_LE(rep.after.settling_2, rep.before.settling_2);
  EXPECT_EQ(g.diagram.entry("dbl").type, "TestDoubler");
  EXPECT_EQ(g.diagram.entry("smc").type, "SlidingModeController");
  const Json doc = diagram_file_to_json(g);
  EXPECT_EQ(doc["plugins"], Json::array({TEST_GOOD_PLUGIN}));
  const DiagramFile back = load_diagram_json(doc, "<deovershoot>");
  EXPECT_TRUE(back.diagram.has_block("dbl"));
  const Result r = simulate(back.diagram, back.options);
  const auto y = r.column("plant.y");
  EXPECT_LT((*std::max_element(y.begin(), y.end()) - 0.1) / 0.1, 0.005);
}

TEST(Deovershoot, SubsystemsAndObjectBlocks) {
  // Subsystems are copied as subsystems (the new diagram saves and loads again) ...
  const DiagramFile f = load_diagram_file(
      std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/subsystem_feedback.json", {{"ki", 60}});
  DeovershootReport rep;
  const DiagramFile g = deovershoot(f, "ref", "plant.y", {}, &rep);
  EXPECT_GT(rep.before.overshoot, 0.2);
  EXPECT_LT(rep.after.overshoot, 0.005);
  EXPECT_TRUE(g.diagram.entry("ctrl").subsystem != nullptr);
  EXPECT_NO_THROW(load_diagram_json(diagram_file_to_json(g), "<deovershoot>"));

  // ... and a block added as an object (as Python blocks are) is shared as it is: the new
  // diagram runs but cannot be saved. Here the mass-spring-damper's plant.
  DiagramFile h = load_diagram_file(kMsd);
  const std::shared_ptr<const Block> plant = h.diagram.entry("plant").block;
  Diagram objects;
  for (const auto& e : h.diagram.entries())
    if (e.name == "plant")
      objects.add_block(e.name, plant, "ObjectPlant");
    else
      objects.add(e.type, e.name, e.params);
  for (const auto& c : h.diagram.connections()) objects.connect(c.from, c.to);
  h.diagram = objects;
  const DiagramFile k = deovershoot(h, "ref", "plant.y", {}, &rep);
  EXPECT_LT(rep.after.overshoot, 0.005);
  EXPECT_EQ(k.diagram.entry("plant").block, plant);
  EXPECT_THROW_MSG(diagram_file_to_json(k), DiagramError, "plant", "added as a C++ object");
}

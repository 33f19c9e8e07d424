// The simulation settings' table is the one source of parsing, checking, saving and the schema.
#include <gtest/gtest.h>

#include "blocksim/describe.hpp"
#include "blocksim/diagram_file.hpp"
#include "test_support.hpp"

namespace blocksim {
namespace {

// Every setting at a value other than its default.
SimOptions all_changed() {
  SimOptions o;
  o.t_start = -1;
  o.t_end = 3;
  o.method = Method::Adams;
  o.linear_solver = LinearSolver::Band;
  o.jacobian = JacobianMethod::DifferenceQuotient;
  o.algebraic_loops = AlgebraicLoops::Solve;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.max_step = 0.1;
  o.initial_step = 1e-4;
  o.max_steps = 1234;
  o.output_step = 0.5;
  o.output_times = {0, 1.5};
  o.log_steps = true;
  o.log_events = true;
  o.log = {"c.y"};
  o.max_consecutive_events = 7;
  o.min_event_gap = 1e-12;
  o.zeno_events = 9;
  o.zeno_max_ratio = 0.9;
  o.zeno_shrink = 1e-4;
  o.max_samples = 99;
  o.timeout = 5;
  return o;
}

TEST(SimOptionTable, EveryRowRoundTripsThroughJson) {
  const SimOptions o = all_changed();
  const Json j = sim_options_to_json(o);
  const auto& table = sim_option_table();
  EXPECT_EQ(j.size(), table.specs().size()) << j.dump();  // each row differs from its default
  const SimOptions back = sim_options_from_json(j);
  EXPECT_EQ(table.to_json(back), table.to_json(o));
  EXPECT_EQ(sim_options_to_json(SimOptions{}), Json::object());  // defaults are not saved
}

TEST(SimOptionTable, MinEventGapAndLogAreSettingsOfTheFile) {
  const Json doc = {{"version", 1},
                    {"blocks", {{{"name", "c"}, {"type", "Constant"}}}},
                    {"simulation", {{"min_event_gap", 1e-12}, {"log", {"c.y"}}, {"t_end", 1}}}};
  const DiagramFile f = load_diagram_json(doc, "doc");
  EXPECT_EQ(f.options.min_event_gap, 1e-12);
  EXPECT_EQ(f.options.log, std::vector<std::string>{"c.y"});
  // Saved and loaded again: the same settings.
  const DiagramFile g = load_diagram_json(diagram_to_json(f.diagram, &f.options), "saved");
  EXPECT_EQ(sim_option_table().to_json(g.options), sim_option_table().to_json(f.options));
}

TEST(SimOptionTable, SchemaListsExactlyTheTableRows) {
  const Json schema = diagram_json_schema(default_registry());
  const Json& props = schema["properties"]["simulation"]["properties"];
  std::vector<std::string> in_schema, in_table;
  for (auto it = props.begin(); it != props.end(); ++it) in_schema.push_back(it.key());
  for (const auto& s : sim_option_table().specs()) in_table.push_back(s.name);
  std::sort(in_table.begin(), in_table.end());
  EXPECT_EQ(in_schema, in_table);  // nlohmann's object keys are sorted
  EXPECT_EQ(props["solver"]["enum"], Json({"bdf", "adams"}));
  EXPECT_EQ(props["log"]["type"], "array");
}

TEST(SimOptionTable, DescribeNamesEveryRow) {
  const std::string md = describe_sim_options_markdown(), text = describe_sim_options_text();
  for (const auto& s : sim_option_table().specs()) {
    EXPECT_NE(md.find("| `" + s.name + "` |"), std::string::npos) << s.name;
    EXPECT_NE(text.find("  " + s.name + " ("), std::string::npos) << s.name;
  }
}

TEST(SimOptionTable, UnknownAndBadSettingsNameThemselves) {
  EXPECT_THROW_MSG(sim_options_from_json({{"rtoll", 1e-6}}), ParamError,
                   "simulation: parameter \"rtoll\"", "did you mean \"rtol\"?");
  EXPECT_THROW_MSG(sim_options_from_json({{"output_step", -0.1}}), ParamError,
                   "parameter \"output_step\": must be >= 0, got -0.1");
  EXPECT_THROW_MSG(sim_options_from_json({{"solver", "rk4"}}), ParamError,
                   "must be one of bdf, adams");
  EXPECT_THROW_MSG(sim_options_from_json({{"log", {"a", 1}}}), ParamError,
                   "parameter \"log[1]\": expected a string");
  EXPECT_THROW_MSG(sim_options_from_json({{"max_samples", 1e16}}), ParamError,
                   "expected an integer of at most 1e15");
}

}  // namespace
}  // namespace blocksim

// Simulink's block names load as aliases of blocksim's types: a note per use, the diagram keeps
// blocksim's name (saved files use it), describe and the JSON Schema list them.
#include <gtest/gtest.h>

#include "blocksim/describe.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(SimulinkAliases, LoadWithANoteAndSaveUnderBlocksimsName) {
  const Json doc = parse_json_text(R"({"version": 1,
    "blocks": [{"name": "u", "type": "Constant", "params": {"value": 2}},
               {"name": "lag", "type": "TransferFcn", "params": {"num": [1], "den": [1, 1]}},
               {"name": "sat", "type": "Saturate", "params": {"lower": 0, "upper": 1}}],
    "connections": [["u.y", "lag.u"], ["lag.y", "sat.u"]]})",
                                   "sl.json");
  const DiagramFile f = load_diagram_json(doc, "sl.json");
  ASSERT_EQ(f.notes.size(), 2u);
  EXPECT_NE(f.notes[0].find("sl.json:/blocks/1/type: block \"lag\""), std::string::npos);
  EXPECT_NE(f.notes[0].find("\"TransferFcn\" is Simulink's name; loaded as TransferFunction"),
            std::string::npos);
  EXPECT_EQ(f.diagram.entry("lag").type, "TransferFunction");
  SimOptions o;
  o.t_end = 5;
  EXPECT_NEAR(simulate(*f.model, o).at("sat.y", 5.0), 1.0, 1e-12);  // 2 (1 - e^-5) > 1
  const Json saved = diagram_to_json(f.diagram);
  EXPECT_EQ(saved["blocks"][1]["type"], "TransferFunction");
}

TEST(SimulinkAliases, EveryAliasNamesARegisteredTypeAndIsDocumented) {
  const Registry& r = default_registry();
  EXPECT_EQ(*r.alias_of("TransferFcn"), "TransferFunction");
  EXPECT_EQ(r.alias_of("TransferFunction"), nullptr);
  EXPECT_EQ(&r.get("Sin"), &r.get("Sine"));
  EXPECT_NE(describe_text(r, "Sine").find("Simulink's names Sin, SineWave"), std::string::npos);
  const Json schema = diagram_json_schema(r);
  bool listed = false;
  for (const auto& b : schema["definitions"]["block"]["oneOf"])
    if (b["properties"]["type"].contains("enum"))
      for (const auto& n : b["properties"]["type"]["enum"]) listed = listed || n == "Saturate";
  EXPECT_TRUE(listed);
  // Unknown names are suggested among both, every closest one.
  EXPECT_THROW_MSG(r.get("TransferFnc"), DiagramError, "did you mean \"TransferFcn\"?");
}

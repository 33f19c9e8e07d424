// Simulink's block names load as aliases of blocksim's types: a note per name per load, the diagram
// keeps blocksim's name (saved files use it), describe and the JSON Schema list them.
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

// Simulink's names, as Simulink writes them, go to the block a Simulink user means: those that
// are a type or an alias load as it; the others fail with a hint that names it (and why).
TEST(SimulinkAliases, SimulinkNamesLoadAsTheBlockMeant) {
  const Registry& r = default_registry();
  const std::vector<std::pair<const char*, const char*>> loads = {
      {"Constant", "Constant"},
      {"Gain", "Gain"},
      {"Sum", "Sum"},
      {"Product", "Product"},
      {"Integrator", "Integrator"},
      {"Derivative", "Derivative"},
      {"TransferFcn", "TransferFunction"},
      {"StateSpace", "StateSpace"},
      {"ZeroOrderHold", "ZeroOrderHold"},
      {"UnitDelay", "UnitDelay"},
      {"Saturate", "Saturation"},
      {"DeadZone", "DeadZone"},
      {"Relay", "Relay"},
      {"Switch", "Switch"},
      {"Step", "Step"},
      {"Ramp", "Ramp"},
      {"Sin", "Sine"},
      {"DiscretePulseGenerator", "Pulse"},
      {"Clock", "Clock"},
      {"Mux", "Mux"},
      {"Demux", "Demux"},
      {"Scope", "Recorder"},
      {"ToWorkspace", "Recorder"},
      {"FromWorkspace", "FromTable"},
      {"Lookup_n-D", "Lookup1D"},
      {"RateLimiter", "RateLimiter"},
      {"Quantizer", "Quantizer"},
      {"Backlash", "Backlash"},
      {"CoulombicFriction", "CoulombViscousFriction"},
      {"Fcn", "Fcn"},
      {"MATLABFcn", "Fcn"},
      {"DiscreteTransferFcn", "DiscreteTransferFunction"},
      {"DiscreteIntegrator", "DiscreteIntegrator"},
      {"DiscreteStateSpace", "DiscreteStateSpace"},
      {"PIDController", "PID"},
      {"TransportDelay", "TransportDelay"},
      {"VariableTransportDelay", "VariableTransportDelay"},
      {"Abs", "Abs"},
      {"Signum", "Sign"},
      {"MinMax", "MinMax"},
      {"RelationalOperator", "RelationalOperator"},
      {"Logic", "LogicalOperator"},
      {"Memory", "Memory"},
      {"HitCross", "HitCrossing"},
      {"Inport", "Inport"},
      {"Outport", "Outport"},
  };
  for (const auto& [simulink, type] : loads) EXPECT_EQ(r.get(simulink).name, type) << simulink;
}

TEST(SimulinkAliases, SimulinkNamesThatDoNotLoadHintTheBlockMeant) {
  const Registry& r = default_registry();
  const std::vector<std::pair<const char*, std::vector<std::string>>> hints = {
      {"From", {"no Goto/From blocks", "\"connections\"", "Inport/Outport"}},
      {"Goto", {"no Goto/From blocks", "\"connections\""}},
      {"Delay", {"UnitDelay", "one sample", "TransportDelay", "continuous time"}},
      {"Add", {"Sum", "\"++\""}},
      {"Subtract", {"Sum with \"signs\": \"+-\""}},
      {"Divide", {"Product with \"ops\": \"*/\""}},
      {"Terminator", {"no Terminator", "unconnected"}},
      {"Ground", {"no Ground", "Constant"}},
      {"In1", {"Inport", "named after the blocks"}},
      {"Out1", {"Outport", "named after the blocks"}},
      {"Display", {"Recorder"}},
      {"To Workspace", {"Recorder", "ToFile"}},
      {"From Workspace", {"did you mean \"FromTable\"?", "FromWorkspace"}},
      {"From File", {"FromTable"}},
      {"Transfer Fcn", {"did you mean \"TransferFunction\"?", "TransferFcn", "without spaces"}},
      {"State-Space", {"did you mean \"StateSpace\"?", "hyphens"}},
      {"Zero-Order Hold", {"did you mean \"ZeroOrderHold\"?"}},
      {"Unit Delay", {"did you mean \"UnitDelay\"?"}},
      {"Dead Zone", {"did you mean \"DeadZone\"?"}},
      {"Sine Wave", {"did you mean \"Sine\"?"}},
      {"Pulse Generator", {"did you mean \"Pulse\"?"}},
      {"Lookup Table", {"Lookup1D"}},
      {"1-D Lookup Table", {"Lookup1D"}},
      {"2-D Lookup Table", {"Lookup2D"}},
      {"Rate Limiter", {"did you mean \"RateLimiter\"?"}},
      {"Coulomb & Viscous Friction", {"did you mean \"CoulombViscousFriction\"?"}},
      {"MATLAB Fcn", {"did you mean \"Fcn\"?"}},
      {"Interpreted MATLAB Function", {"Fcn"}},
      {"Discrete Transfer Fcn", {"did you mean \"DiscreteTransferFunction\"?"}},
      {"Discrete-Time Integrator", {"DiscreteIntegrator"}},
      {"Discrete State-Space", {"did you mean \"DiscreteStateSpace\"?"}},
      {"PID Controller", {"did you mean \"PID\"?"}},
      {"Transport Delay", {"did you mean \"TransportDelay\"?"}},
      {"Variable Transport Delay", {"did you mean \"VariableTransportDelay\"?"}},
      {"Relational Operator", {"did you mean \"RelationalOperator\"?"}},
      {"Logical Operator", {"did you mean \"LogicalOperator\"?"}},
      {"Hit Crossing", {"did you mean \"HitCrossing\"?"}},
      {"Multiport Switch", {"did you mean \"MultiportSwitch\"?"}},
      {"Zero-Pole", {"TransferFunction"}},
      {"Band-Limited White Noise", {"issue 29", "DisturbanceSource", "\"noise\""}},
      {"Random Number", {"issue 29", "DisturbanceSource"}},
      {"Uniform Random Number", {"issue 29", "DisturbanceSource"}},
  };
  for (const auto& [name, fragments] : hints) {
    EXPECT_FALSE(r.contains(name)) << name;
    try {
      r.get(name);
      ADD_FAILURE() << name << " loads";
    } catch (const DiagramError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("unknown block type \"" + std::string(name) + "\""), std::string::npos);
      for (const auto& f : fragments)
        EXPECT_NE(msg.find(f), std::string::npos) << name << ": " << msg << "\n  lacks: " << f;
    }
  }
  // What they used to suggest: blocks no Simulink user means by these names.
  EXPECT_EQ(r.unknown_type_hint("From").find("FromTable"), std::string::npos);
  EXPECT_EQ(r.unknown_type_hint("Delay").find("DelayRobustSMC"), std::string::npos);
  // Other misspellings still get the closest names.
  EXPECT_EQ(r.unknown_type_hint("Integrater"), "did you mean \"Integrator\"?");
  Registry copy = r;
  EXPECT_THROW(copy.hint("Gain", "a registered type needs no hint"), DiagramError);
}

// A file says where the unknown name is and gives the hint.
TEST(SimulinkAliases, AFileWithASimulinkNameGetsTheHintAtTheBlock) {
  const Json doc = parse_json_text(R"({"version": 1,
    "blocks": [{"name": "u", "type": "Constant"}, {"name": "d", "type": "Delay"}],
    "connections": [["u.y", "d.u"]]})",
                                   "d.json");
  EXPECT_THROW_MSG(load_diagram_json(doc, "d.json"), DiagramError,
                   "d.json:/blocks/1/type: block \"d\" (type Delay): unknown block type \"Delay\"",
                   "Hint: Simulink's Delay (N samples) is UnitDelay here");
}

// Scope (a Recorder here) is noted once per load, however many blocks use it.
TEST(SimulinkAliases, ASimulinkNameIsNotedOncePerLoad) {
  Json doc = parse_json_text(R"({"version": 1, "blocks": [{"name": "u", "type": "Constant"}],
    "connections": []})",
                             "s.json");
  for (const char* s : {"s1", "s2", "s3"}) {
    doc["blocks"].push_back({{"name", s}, {"type", "Scope"}});
    doc["connections"].push_back({"u.y", std::string(s) + ".u"});
  }
  doc["blocks"].push_back({{"name", "lag"}, {"type", "TransferFcn"}});
  doc["connections"].push_back({"u.y", "lag.u"});
  const DiagramFile f = load_diagram_json(doc, "s.json");
  ASSERT_EQ(f.notes.size(), 2u);
  EXPECT_NE(f.notes[0].find("s.json:/blocks/1/type: block \"s1\" (type Scope): \"Scope\" is "
                            "Simulink's name; loaded as Recorder (and in 2 more blocks)"),
            std::string::npos)
      << f.notes[0];
  EXPECT_EQ(f.notes[1].find("more block"), std::string::npos) << f.notes[1];
  EXPECT_EQ(f.diagram.entry("s3").type, "Recorder");
}

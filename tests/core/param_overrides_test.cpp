// Every parameter of every block type is set by name the way a file writes it: --set's text
// (JSON, an expression of the diagram's parameters, or bare text for a text kind) and
// load(overrides=)'s JSON values go through value_from_text and set_block_parameter and give
// the block that a file with the value gives. The independent reference is Diagram::add with
// the typed JSON value (what a file's "params" hold once read).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "blocksim/diagram_file.hpp"
#include "blocksim/rebind.hpp"
#include "blocksim/registry.hpp"
#include "buildable_params.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// A CSV table for FromTable's "file" (t and one signal), one per test process: ctest runs the
// tests of this file side by side, and each rewrites it. Removed when the process exits.
std::string table_csv(const std::string& name) {
  struct RemovedAtExit {
    std::vector<std::string> paths;
    ~RemovedAtExit() {
      for (const auto& p : paths) std::filesystem::remove(p);
    }
  };
  static RemovedAtExit written;
  const std::string path =
      (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name)).string();
  std::ofstream(path) << "t,y\n0,0\n1,2\n";
  if (std::find(written.paths.begin(), written.paths.end(), path) == written.paths.end())
    written.paths.push_back(path);
  return path;
}

// Parameters that build the type, for setting `param` (FromTable's file replaces its arrays,
// a Fcn with other inputs needs an expression that holds for any number of them).
Json base_params(const BlockType& type, const std::string& param) {
  Json p = buildable_params(type);
  if (type.name == "Fcn" && param == "inputs") p["expr"] = "2*t";
  if (type.name == "Integrator" && param == "reset_to") p["reset"] = "rising";  // input needs it
  if (type.name == "FromTable" && param == "file") {
    p["time"] = Json::array();
    p["values"] = Json::array();
    p["file"] = table_csv("overrides_a.csv");
  }
  return p;
}

// Values of `spec`'s kind other than its default `def`, the likeliest valid first; the
// reference decides which are valid.
std::vector<Json> candidates(const ParamSpec& spec, const Json& def) {
  std::vector<Json> out;
  switch (spec.kind) {
    case ParamKind::Number: {
      const double x = def.is_number() ? def.get<double>() : 0.0;
      for (double v : {x + 0.5, 2 * x + 1, x / 2, x - 0.5, 0.25, 0.75, 2.0, -1.0, 1e-3})
        out.push_back(v);
      break;
    }
    case ParamKind::Integer: {
      const long n = def.is_number() ? def.get<long>() : 0;
      for (long v : {n + 1, n + 2, n - 1, 2L, 3L, 0L}) out.push_back(v);
      break;
    }
    case ParamKind::Boolean:
      out.push_back(!(def.is_boolean() && def.get<bool>()));
      break;
    case ParamKind::String:
      for (const auto& c : spec.check.choices) out.push_back(c);
      for (const char* s : {"+-", "-+", "*/", "/*", "u*2", "sin(u) + 1"}) out.push_back(s);
      out.push_back(table_csv("overrides_b.csv"));
      break;
    case ParamKind::Vector: {
      std::vector<double> v;
      for (const auto& e : def)
        if (e.is_number()) v.push_back(e.get<double>());
      Json doubled = Json::array(), shifted = Json::array();
      for (double x : v) doubled.push_back(2 * x);
      for (double x : v) shifted.push_back(x + 1);
      out = {doubled, shifted, {1.0, 2.0}, {0.5}, {1.0, 2.0, 3.0}, {2.0, 1.0}};
      break;
    }
    case ParamKind::Matrix: {
      Json doubled = Json::array();
      for (const auto& row : def) {
        Json r = Json::array();
        for (const auto& e : row) r.push_back(e.is_number() ? 2 * e.get<double>() + 1 : 1.0);
        doubled.push_back(r);
      }
      out = {doubled, {{2.0}}, {{0.0}, {2.0}}, {{1.0, 0.0}, {0.0, 1.0}}, {{-1.0}}};
      break;
    }
    case ParamKind::Strings:
      out = {{"a"}};
      break;
  }
  return out;
}

// One parameter of one type with a valid value other than its base, and the block's
// parameters a file with that value gives (normalized: every parameter).
struct Setting {
  std::string type, param;
  const ParamSpec* spec = nullptr;
  Json base, value, expected;
  bool same_ports = false;  // the value leaves the ports as the base has them
};

bool same_ports(const Block& a, const Block& b) {
  auto same = [](const auto& x, const auto& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].name != y[i].name || x[i].width != y[i].width) return false;
    return true;
  };
  return same(a.inputs(), b.inputs()) && same(a.outputs(), b.outputs());
}

// For every type and parameter, the first candidate the reference accepts and that changes the
// block; `missing` lists the parameters no candidate could set.
std::vector<Setting> every_parameter(std::vector<std::string>& missing) {
  const Registry& r = default_registry();
  std::vector<Setting> out;
  for (const auto& type : r.names()) {
    if (type == "Inport" || type == "Outport") continue;  // subsystem ports: below
    const BlockType& t = r.get(type);
    for (const auto& spec : t.params) {
      Setting s{type, spec.name, &spec, base_params(t, spec.name), {}, {}, false};
      Diagram d0;
      d0.add(type, "b", s.base);
      const Json before = d0.entry("b").params;
      for (const Json& v : candidates(spec, before.at(spec.name))) {
        Json p = s.base;
        p[spec.name] = v;
        try {
          Diagram d;
          d.add(type, "b", p);
          if (d.entry("b").params == before) continue;
          s.value = v;
          s.expected = d.entry("b").params;
          s.same_ports = same_ports(*d.entry("b").block, *d0.entry("b").block);
          break;
        } catch (const Error&) {
        }
      }
      if (s.value.is_null())
        missing.push_back(type + "." + spec.name);
      else
        out.push_back(s);
    }
  }
  return out;
}

// The ways a command line writes `s.value`, with the diagram parameters they use: JSON text;
// for text kinds the bare text; for numeric kinds an expression of diagram parameters.
std::vector<std::pair<std::string, Json>> command_line_forms(const Setting& s) {
  std::vector<std::pair<std::string, Json>> forms = {{s.value.dump(), Json::object()}};
  switch (s.spec->kind) {
    case ParamKind::String:
      forms.push_back({s.value.get<std::string>(), Json::object()});
      break;
    case ParamKind::Number:
    case ParamKind::Integer:
      forms.push_back({"2*half", {{"half", s.value.get<double>() / 2}}});
      break;
    case ParamKind::Vector:
    case ParamKind::Matrix:
      forms.push_back({"given", {{"given", s.value}}});
      break;
    default:
      break;
  }
  return forms;
}

TEST(ParamOverrides, EveryParameterOfEveryTypeHasAValueToSet) {
  std::vector<std::string> missing;
  const auto all = every_parameter(missing);
  EXPECT_TRUE(missing.empty()) << "no value found for " << ::testing::PrintToString(missing);
  std::set<ParamKind> kinds;
  for (const auto& s : all) kinds.insert(s.spec->kind);
  for (ParamKind k : {ParamKind::Number, ParamKind::Integer, ParamKind::Boolean, ParamKind::String,
                      ParamKind::Vector, ParamKind::Matrix})
    EXPECT_TRUE(kinds.count(k)) << to_string(k);
  EXPECT_GT(all.size(), 200u);
}

// --set BLOCK.PARAM=TEXT, as the CLI reads it (parse_override), on a diagram: the block equals
// the file's for every form of the value.
TEST(ParamOverrides, CommandLineTextSetsEveryParameterAsTheFileDoes) {
  std::vector<std::string> missing;
  for (const auto& s : every_parameter(missing))
    for (const auto& [text, parameters] : command_line_forms(s)) {
      const std::string arg = "b." + s.param + "=" + text;
      try {
        Diagram d;
        d.add(s.type, "b", s.base);
        set_block_parameter(d, parameters, parse_override(arg));
        EXPECT_EQ(d.entry("b").params, s.expected) << s.type << ": --set " << arg;
      } catch (const Error& e) {
        ADD_FAILURE() << s.type << ": --set " << arg << ": " << e.what();
      }
    }
}

// load(overrides={...}) and simulate(params=...) pass JSON values (Python's): the value itself,
// and for numeric kinds an expression string.
TEST(ParamOverrides, JsonValuesSetEveryParameterAsTheFileDoes) {
  std::vector<std::string> missing;
  for (const auto& s : every_parameter(missing)) {
    std::vector<std::pair<Json, Json>> forms = {{s.value, Json::object()}};
    if (s.spec->kind == ParamKind::Number || s.spec->kind == ParamKind::Integer)
      forms.push_back({"2*half", {{"half", s.value.get<double>() / 2}}});
    for (const auto& [value, parameters] : forms) {
      try {
        Diagram d;
        d.add(s.type, "b", s.base);
        set_block_parameter(d, parameters, {"b." + s.param, value});
        EXPECT_EQ(d.entry("b").params, s.expected) << s.type << "." << s.param << " = " << value;
      } catch (const Error& e) {
        ADD_FAILURE() << s.type << "." << s.param << " = " << value << ": " << e.what();
      }
    }
  }
}

// Through the loader: one document with a block per parameter (its inputs driven by
// Constants), every value given as --set text; the loaded blocks equal the file's.
TEST(ParamOverrides, LoaderAppliesEveryOverrideAsTheFileDoes) {
  std::vector<std::string> missing;
  Json doc = {{"version", 1},
              {"parameters", Json::object()},
              {"blocks", Json::array()},
              {"connections", Json::array()}};
  std::vector<Override> overrides;
  std::vector<std::pair<std::string, Json>> expected;
  std::set<ParamKind> kinds;
  int i = 0;
  for (const auto& s : every_parameter(missing)) {
    if (!s.same_ports) continue;  // a value that changes the ports would break the connections
    const std::string name = "b" + std::to_string(i++);
    doc["blocks"].push_back({{"name", name}, {"type", s.type}, {"params", s.base}});
    Diagram d;
    d.add(s.type, "b", s.base);
    for (const auto& port : d.entry("b").block->inputs()) {
      const std::string src = name + "_" + port.name;
      doc["blocks"].push_back({{"name", src},
                               {"type", "Constant"},
                               {"params", {{"value", std::vector<double>(port.width, 0.5)}}}});
      doc["connections"].push_back({src + ".y", name + "." + port.name});
    }
    const auto forms = command_line_forms(s);
    const auto& [text, parameters] = forms.back();  // the bare text or an expression, if any
    for (auto it = parameters.begin(); it != parameters.end(); ++it)
      doc["parameters"][it.key() + std::to_string(i)] = it.value();
    std::string arg = text;
    if (!parameters.empty())  // the expression over this block's own copy of the parameter
      arg = text == "given" ? "given" + std::to_string(i) : "2*half" + std::to_string(i);
    overrides.push_back(parse_override(name + "." + s.param + "=" + arg));
    expected.emplace_back(name, s.expected);
    kinds.insert(s.spec->kind);
  }
  EXPECT_GT(expected.size(), 150u);
  EXPECT_EQ(kinds.size(), 6u);  // number, integer, boolean, string, vector, matrix
  const DiagramFile f = load_diagram_json(doc, "all.json", ".", overrides);
  for (const auto& [name, params] : expected)
    EXPECT_EQ(f.diagram.entry(name).params, params) << name;
}

const char* const kPiLoop = R"({"version": 1, "parameters": {"Kp": 2},
  "blocks": [{"name": "r", "type": "Step", "params": {"time": 2, "initial": 1, "final": 0.2}},
             {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
             {"name": "pi", "type": "PID", "params": {"kp": "Kp", "ki": 4, "u_max": 0.5,
                                                      "anti_windup": "clamping",
                                                      "input": "error"}},
             {"name": "plant", "type": "TransferFunction", "params": {"num": [1], "den": [1, 1]}}],
  "connections": [["r.y", "e.u1"], ["plant.y", "e.u2"], ["e.y", "pi.e"], ["pi.u", "plant.u"]],
  "simulation": {"t_end": 5}})";  // saturated until the step down at t = 2

TEST(ParamOverrides, ABadChoiceNamesTheBlockTheParameterAndTheChoices) {
  const Json doc = parse_json_text(kPiLoop, "pi.json");
  EXPECT_EQ(load_diagram_json(doc, "pi.json", ".", {parse_override("pi.anti_windup=none")})
                .diagram.entry("pi")
                .params["anti_windup"],
            "none");
  EXPECT_EQ(load_diagram_json(doc, "pi.json", ".", {parse_override("pi.anti_windup=\"none\"")})
                .diagram.entry("pi")
                .params["anti_windup"],
            "none");
  EXPECT_THROW_MSG(load_diagram_json(doc, "pi.json", ".", {parse_override("pi.anti_windup=clamp")}),
                   DiagramError, "--set pi.anti_windup: block \"pi\" (type PID)",
                   "parameter \"anti_windup\": must be one of none, clamping, back_calculation",
                   "got \"clamp\"", "did you mean \"clamping\"?");
  // A numeric parameter still reads text as an expression of the diagram's parameters.
  EXPECT_EQ(load_diagram_json(doc, "pi.json", ".", {parse_override("pi.kp=2*Kp+1")})
                .diagram.entry("pi")
                .params["kp"],
            5.0);
  EXPECT_THROW_MSG(load_diagram_json(doc, "pi.json", ".", {parse_override("pi.kp=none")}),
                   DiagramError, "--set pi.kp:", "unknown parameter \"none\"");
  // Text that reads as JSON is JSON: a number for a text parameter is refused, naming it.
  EXPECT_THROW_MSG(load_diagram_json(doc, "pi.json", ".", {parse_override("e.signs=2")}),
                   DiagramError, "--set e.signs: block \"e\" (type Sum)",
                   "parameter \"signs\": expected a string, got number");
}

// A sweep's cases set text parameters too (Rebinder, with and without reloading), and a case
// runs as the file that writes its value.
TEST(ParamOverrides, SweepCasesSetTextParametersAsTheFileDoes) {
  const Json doc = parse_json_text(kPiLoop, "pi.json");
  SimOptions o;
  o.t_end = 5;
  o.output_times = {1.0, 2.5, 3.0, 5.0};
  const Result clamped = simulate(*load_diagram_json(doc, "pi.json").model, o);
  for (const char* aw : {"none", "back_calculation"}) {
    Json written = doc;
    written["blocks"][2]["params"]["anti_windup"] = aw;
    const Result reference = simulate(*load_diagram_json(written, "w.json").model, o);
    EXPECT_GT(std::fabs(reference.at("plant.y", 3.0) - clamped.at("plant.y", 3.0)), 1e-3) << aw;
    for (const auto& targets : {std::vector<std::string>{"pi.anti_windup"},
                                std::vector<std::string>{"pi.anti_windup", "Kp"}}) {
      const Rebinder binder(load_diagram_json(doc, "pi.json"), targets);
      std::vector<Json> values = {value_from_text(aw)};
      if (targets.size() == 2) values.push_back(2);
      const auto c = binder.bind(values);
      const Result r = simulate(*c.model, o);
      for (double t : o.output_times)
        EXPECT_EQ(r.at("plant.y", t), reference.at("plant.y", t)) << aw << " at t = " << t;
    }
  }
}

}  // namespace

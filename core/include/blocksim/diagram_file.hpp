// Diagram files: the versioned JSON format (docs/diagram-format.md), loaded with every error
// reported at once (file:line:column for syntax, file:JSON-pointer plus block for the rest),
// and saved back so that load -> save -> load simulates identically.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/limits.hpp"
#include "blocksim/params.hpp"
#include "blocksim/simulator.hpp"

namespace blocksim {

inline constexpr int kDiagramFormatVersion = 1;

// A value set by name from outside a file: a diagram parameter ("Kp") or a block parameter
// ("pid.kp"), from --set, load(overrides=), simulate(params=) or a sweep's cases. Every one is
// read as a file's "params" entry is (evaluate_param): a numeric kind (number, integer, vector,
// matrix) evaluates expression strings of the diagram's parameters ("2*a"); a text kind (a
// string such as a Fcn's expr or a Sum's signs, a choice such as anti_windup, a file name), a
// boolean and a list of strings take the value as it is.
struct Override {
  std::string target;
  Json value;
};
// A value given as text (the command line's --set, a sweep's single value): JSON when it reads
// as JSON (2.5, [1, 2], true, "text"), otherwise the text itself as a string, which a text
// parameter takes as it is and a numeric one evaluates as an expression.
Json value_from_text(const std::string& text);
// "NAME=VALUE" -> {NAME, value_from_text(VALUE)}; throws ParamError without a '='.
Override parse_override(const std::string& text);
// Sets `o` ("block.param") on `diagram` as loading a file with it would: the value evaluated
// for the parameter's kind with the diagram's evaluated parameter table `parameters`, then
// Diagram::set_params (which checks it: a bad choice names the block, the parameter and the
// choices). Throws Error; a subsystem's or custom block's parameters cannot be set.
void set_block_parameter(Diagram& diagram, const Json& parameters, const Override& o,
                         const Registry& registry = default_registry());

// What loading does with a diagram's "plugins" list. Plugins are code: nothing is executed
// without the user's consent.
enum class PluginPolicy {
  LoadedOnly,  // use plugins already loaded (--plugin, load_plugin()); any other is an error
  Allow,       // load them (--allow-plugins, allow_plugins=True)
  Never,       // validate: load none; blocks of unknown types are listed as not checked
};

// Limits on what one load may build, checked before the work they protect.
struct LoadLimits {
  long max_blocks = 200000;  // blocks in all subsystem instances together
  long max_subsystem_instances = 20000;
  // Declared elements (Block::declared_elements: port widths, states, partials...) in all
  // instances together, counted after each block is built (one block: kMaxBlockElements).
  long max_elements = kMaxModelElements;
  std::size_t max_file_bytes = 64u << 20;
};

struct LoadOptions {
  std::vector<Override> overrides;
  // Replaces the file's algebraic_loops setting, which compiling the model needs (the CLI's
  // --sim algebraic_loops=...).
  std::optional<AlgebraicLoops> algebraic_loops;
  PluginPolicy plugins = PluginPolicy::LoadedOnly;
  LoadLimits limits;
  // How messages name the override of a target, "%" standing for it: the CLI's "--set %",
  // Python's 'params={"%": ...}' (whatever the caller passed the overrides as).
  std::string override_syntax = "--set %";
};

struct DiagramFile {
  Diagram diagram;
  SimOptions options;  // from "simulation" and "log"
  std::string description;
  Json parameters = Json::object();  // the evaluated parameter table
  std::vector<std::string> plugins;  // as resolved paths
  Json metadata;                     // free data the engine ignores (layout, authors...)
  std::string path;                  // "" when loaded from a JSON value
  std::string origin;                // what messages call the document (the path, or "<dict>")
  std::string base_dir;              // where its relative "file" references resolve from
  // With PluginPolicy::Never: what could not be checked without loading plugins.
  std::vector<std::string> unchecked;
  // What loaded but is worth telling ("FILE:/blocks/2/type: block "motor": "TransferFcn" is
  // Simulink's name, loaded as TransferFunction"); front ends show them.
  std::vector<std::string> notes;
  // The top document as parsed: load_diagram_json(*source, path, ...) with other overrides
  // re-evaluates the parameters without reading the file again.
  std::shared_ptr<const Json> source;
  // The diagram parameters that each top-level block's parameters use, directly or through
  // other parameters, by block name ("simulation": the settings; "simulation/t_end": one
  // setting). What a parameter sweep has to evaluate again (rebind.hpp).
  std::map<std::string, std::set<std::string>> parameter_uses;
  // `diagram` compiled at load (that is how unconnected inputs and algebraic loops are found);
  // simulate it rather than compiling again. Null when blocks were left unchecked; stale once
  // `diagram` is changed (set_params, connect...): then compile anew.
  std::shared_ptr<const Model> model;
};

// Throws DiagramError listing every problem found ("N problems in FILE:" then one per line).
DiagramFile load_diagram_file(const std::string& path, const LoadOptions& options,
                              const Registry& registry = default_registry());
DiagramFile load_diagram_file(const std::string& path, const std::vector<Override>& overrides = {},
                              const Registry& registry = default_registry());
// `origin` names the document in messages; relative "file" references resolve from `base_dir`.
DiagramFile load_diagram_json(const Json& doc, const std::string& origin,
                              const std::string& base_dir, const LoadOptions& options,
                              const Registry& registry = default_registry());
DiagramFile load_diagram_json(const Json& doc, const std::string& origin,
                              const std::string& base_dir = ".",
                              const std::vector<Override>& overrides = {},
                              const Registry& registry = default_registry());
// Parses JSON text strictly (nesting depth, duplicate keys, number range; see json_reader.hpp);
// throws DiagramError "ORIGIN:line:column: ...".
Json parse_json_text(const std::string& text, const std::string& origin);

// The diagram (subsystems inline, parameters evaluated) with its simulation settings.
Json diagram_to_json(const Diagram& diagram, const SimOptions* options = nullptr,
                     const std::string& description = "");
void save_diagram_file(const std::string& path, const Diagram& diagram,
                       const SimOptions* options = nullptr, const std::string& description = "");

// Graphviz DOT of a diagram (blocks as records with their ports, subsystems as clusters).
std::string diagram_to_dot(const Diagram& diagram);

}  // namespace blocksim

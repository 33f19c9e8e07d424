// Diagram files: the versioned JSON format (docs/diagram-format.md), loaded with every error
// reported at once (file:line:column for syntax, file:JSON-pointer plus block for the rest),
// and saved back so that load -> save -> load simulates identically.
#pragma once

#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/params.hpp"
#include "blocksim/simulator.hpp"

namespace blocksim {

inline constexpr int kDiagramFormatVersion = 1;

// "--set name=value": a diagram parameter ("Kp") or a block parameter ("pid.kp"). The value is
// JSON when it parses as JSON, otherwise an expression string.
struct Override {
  std::string target;
  Json value;
};
Override parse_override(const std::string& text);  // throws ParamError

struct DiagramFile {
  Diagram diagram;
  SimOptions options;  // from "simulation" and "log"
  std::string description;
  Json parameters = Json::object();  // the evaluated parameter table
  std::vector<std::string> plugins;  // as resolved paths
  Json metadata;                     // free data the engine ignores (layout, authors...)
  std::string path;                  // "" when loaded from a JSON value
};

// Throws DiagramError listing every problem found ("N problems in FILE:" then one per line).
DiagramFile load_diagram_file(const std::string& path, const std::vector<Override>& overrides = {},
                              const Registry& registry = default_registry());
// `origin` names the document in messages; relative "file" references resolve from `base_dir`.
DiagramFile load_diagram_json(const Json& doc, const std::string& origin,
                              const std::string& base_dir = ".",
                              const std::vector<Override>& overrides = {},
                              const Registry& registry = default_registry());

// The diagram (subsystems inline, parameters evaluated) with its simulation settings.
Json diagram_to_json(const Diagram& diagram, const SimOptions* options = nullptr,
                     const std::string& description = "");
void save_diagram_file(const std::string& path, const Diagram& diagram,
                       const SimOptions* options = nullptr, const std::string& description = "");

Json sim_options_to_json(const SimOptions& options);
// Applies settings {"t_end": 1, "solver": "bdf", "output_step": 0.01, "log": [...], ...} to
// `base`; throws ParamError naming the setting.
SimOptions sim_options_from_json(const Json& settings, SimOptions base = {});
const std::vector<std::string>& sim_option_names();

// Graphviz DOT of a diagram (blocks as records with their ports, subsystems as clusters).
std::string diagram_to_dot(const Diagram& diagram);

}  // namespace blocksim

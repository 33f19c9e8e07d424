// Documentation generated from the registry: `blocksim describe`, docs/blocks.md and the JSON
// Schema of diagram files all come from the block types' parameter tables, so they cannot drift.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "blocksim/registry.hpp"

namespace blocksim {

std::string describe_text(const Registry& registry, const std::string& type);  // throws
// A block of type `t` with default parameters (its ports as documented), or nullptr for a type
// with required parameters.
std::shared_ptr<Block> default_instance(const BlockType& t);
// What values a parameter allows ("> 0", "one of ..."), or "" when any finite number is.
std::string allowed_text(const ParamSpec& s);
std::string describe_list(const Registry& registry);
std::string describe_markdown(const Registry& registry);
Json diagram_json_schema(const Registry& registry);

// A Markdown table of a parameter table's rows (| name | kind | default | unit | allowed |
// description |), `defaults` holding each row's default value; blocks, simulation settings and
// the design tools' options are documented with it.
std::string param_table_markdown(const std::vector<ParamSpec>& specs, const Json& defaults,
                                 const std::string& first_column);
// The simulation settings (sim_option_table()): as a Markdown table (docs/diagram-format.md
// holds a copy, checked by a test) and as text (`blocksim describe --simulation`).
std::string describe_sim_options_markdown();
std::string describe_sim_options_text();

}  // namespace blocksim

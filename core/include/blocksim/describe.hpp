// Documentation generated from the registry: `blocksim describe`, docs/blocks.md and the JSON
// Schema of diagram files all come from the block types' parameter tables, so they cannot drift.
#pragma once

#include <string>

#include "blocksim/registry.hpp"

namespace blocksim {

std::string describe_text(const Registry& registry, const std::string& type);  // throws
std::string describe_list(const Registry& registry);
std::string describe_markdown(const Registry& registry);
Json diagram_json_schema(const Registry& registry);

}  // namespace blocksim

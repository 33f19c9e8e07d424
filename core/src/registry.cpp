#include "blocksim/registry.hpp"

#include "suggest.hpp"

namespace blocksim {

void Registry::add(BlockType type) {
  if (type.name.empty()) throw DiagramError("a block type needs a name");
  if (types_.count(type.name))
    throw DiagramError("block type \"" + type.name + "\" is already registered",
                       "choose another type name");
  const std::string name = type.name;
  types_.emplace(name, std::move(type));
}

const BlockType& Registry::get(const std::string& name) const {
  auto it = types_.find(name);
  if (it == types_.end())
    throw DiagramError("unknown block type \"" + name + "\"", suggestion_hint(name, names()));
  return it->second;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& kv : types_) out.push_back(kv.first);
  return out;
}

}  // namespace blocksim

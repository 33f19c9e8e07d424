#include "blocksim/registry.hpp"

#include <cctype>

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
  if (it != types_.end()) return it->second;
  if (const std::string* type = alias_of(name)) return types_.at(*type);
  throw DiagramError("unknown block type \"" + name + "\"", unknown_type_hint(name));
}

std::string spelling_key(const std::string& name) {
  std::string key;
  for (const char c : name)
    if (std::isalnum(static_cast<unsigned char>(c)))
      key += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return key;
}

void Registry::hint(const std::string& name, std::string text) {
  if (contains(name))
    throw DiagramError("\"" + name + "\" is a block type's name: it needs no hint");
  hints_[spelling_key(name)] = std::move(text);
}

std::string Registry::unknown_type_hint(const std::string& name) const {
  const std::string key = spelling_key(name);
  if (const auto it = hints_.find(key); it != hints_.end()) return it->second;
  const bool spaced = name.find_first_of(" -_") != std::string::npos;
  const std::string why = spaced ? " (type names are written without spaces or hyphens)" : "";
  for (const auto& kv : types_)
    if (spelling_key(kv.first) == key) return "did you mean \"" + kv.first + "\"?" + why;
  for (const auto& [alias, type] : aliases_)
    if (spelling_key(alias) == key)
      return "did you mean \"" + type + "\"? (Simulink's " + alias + ", which also loads" +
             (spaced ? "; type names are written without spaces or hyphens)" : ")");
  std::vector<std::string> candidates = names();
  for (const auto& kv : aliases_) candidates.push_back(kv.first);
  return suggestion_hint(name, candidates);
}

void Registry::alias(const std::string& name, const std::string& type) {
  if (contains(name)) throw DiagramError("block type name \"" + name + "\" is already registered");
  if (!types_.count(type))
    throw DiagramError("alias \"" + name + "\" of an unknown block type \"" + type + "\"");
  aliases_.emplace(name, type);
}

const std::string* Registry::alias_of(const std::string& name) const {
  const auto it = aliases_.find(name);
  return it == aliases_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::aliases_of(const std::string& type) const {
  std::vector<std::string> out;
  for (const auto& kv : aliases_)
    if (kv.second == type) out.push_back(kv.first);
  return out;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& kv : types_) out.push_back(kv.first);
  return out;
}

}  // namespace blocksim

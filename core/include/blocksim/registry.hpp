// The registry of block types: explicit, one line per type (`registry.add<Gain>()`), no static
// initialisers. A block type B provides:
//   static constexpr const char* kType = "Gain";     // its name in JSON, Python and docs
//   static constexpr const char* kDoc = "y = k u";   // one line for `describe`
//   struct Params {...};  static const ParamTable<Params>& param_table();
//   explicit B(const Params&);
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

struct BlockType {
  std::string name;
  std::string doc;
  std::vector<ParamSpec> params;
  Json defaults;  // every parameter at its default value
  // Builds a block from a JSON object of parameters; throws ParamError.
  std::function<std::shared_ptr<Block>(const Json&)> create;
  // Parameters as the canonical JSON object (defaults filled in) for saving.
  std::function<Json(const Json&)> normalize;
  // The parameter called `param`, or nullptr.
  const ParamSpec* find(const std::string& param) const {
    for (const auto& s : params)
      if (s.name == param) return &s;
    return nullptr;
  }
};

class Registry {
 public:
  template <class B>
  void add() {
    BlockType t;
    t.name = B::kType;
    t.doc = B::kDoc;
    t.params = B::param_table().specs();
    t.defaults = B::param_table().to_json(typename B::Params{});
    t.create = [](const Json& j) { return std::make_shared<B>(B::param_table().parse(j)); };
    t.normalize = [](const Json& j) { return B::param_table().to_json(B::param_table().parse(j)); };
    add(std::move(t));
  }
  // Throws DiagramError when the name is taken.
  void add(BlockType type);

  // A second name for a registered type (Simulink's, e.g. "TransferFcn" for
  // "TransferFunction"): get() and contains() accept it, a diagram stores the type's own name,
  // and loading a file that uses it notes the difference (DiagramFile::notes). Throws
  // DiagramError when the name is taken or the type is not registered.
  void alias(const std::string& name, const std::string& type);
  // The type an alias stands for, or nullptr when `name` is no alias.
  const std::string* alias_of(const std::string& name) const;
  // The aliases of a type, sorted.
  std::vector<std::string> aliases_of(const std::string& type) const;

  // A name users write that is no type here (Simulink's "Delay", "Goto", "Subtract"):
  // `text` becomes the hint of the unknown-type error, naming the block meant and why. Names
  // compare by spelling_key(), so "Band-Limited White Noise" also finds "BandLimitedWhiteNoise".
  // Throws DiagramError for a registered type's or alias's name.
  void hint(const std::string& name, std::string text);
  // The hint for an unknown type `name`: its registered hint(); else, when it is a type's or an
  // alias's name spelt with spaces, hyphens or another case ("Zero-Order Hold", "Transfer
  // Fcn"), that type; else the closest types and aliases ("did you mean").
  std::string unknown_type_hint(const std::string& name) const;

  bool contains(const std::string& name) const {
    return types_.count(name) != 0 || aliases_.count(name) != 0;
  }
  // Throws DiagramError with a "did you mean" hint for an unknown name.
  const BlockType& get(const std::string& name) const;
  std::vector<std::string> names() const;  // the types' own names, not the aliases

 private:
  std::map<std::string, BlockType> types_;
  std::map<std::string, std::string> aliases_;  // alias -> type
  std::map<std::string, std::string> hints_;    // spelling_key(name) -> hint
};

// A name as names are compared for hints: its letters and digits, in lower case
// ("Zero-Order Hold" -> "zeroorderhold", "Coulomb & Viscous Friction" -> "coulombviscousfriction").
std::string spelling_key(const std::string& name);

// The process-wide registry: Inport, Outport and every built-in block. Declared by the engine,
// defined by the block library (blocks/src/builtin.cpp), so that the engine names no block type.
Registry& default_registry();

}  // namespace blocksim

// Values set by name from outside a file (--set, load(overrides=), simulate(params=), sweeps):
// read from text once, then evaluated for the parameter's kind exactly as a file's "params" are
// (evaluate_param), so that every front end accepts what the file format accepts.
#include "blocksim/diagram_file.hpp"
#include "expressions.hpp"

namespace blocksim {

Json value_from_text(const std::string& text) {
  try {
    return parse_json_text(text, "--set");
  } catch (const DiagramError&) {
    return text;  // an expression, or text for a text parameter ("none", "+-", "u > 0")
  }
}

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ParamError("--set", "expected NAME=VALUE or BLOCK.PARAM=VALUE, got \"" + text + "\"");
  return {text.substr(0, eq), value_from_text(text.substr(eq + 1))};
}

void set_block_parameter(Diagram& diagram, const Json& parameters, const Override& o,
                         const Registry& registry) {
  const auto dot = o.target.find('.');
  const std::string block = o.target.substr(0, dot), param = o.target.substr(dot + 1);
  const BlockEntry& e = diagram.entry(block);  // an unknown block: DiagramError with a hint
  if (e.subsystem || e.params.is_null())
    throw ParamError(param, "setting a parameter of a subsystem or custom block is not supported",
                     "set a diagram parameter instead");
  DiagramParameters table;
  for (auto it = parameters.begin(); it != parameters.end(); ++it)
    table.define(it.key(), it.value());
  // An unknown parameter (no row) is passed on: set_params rejects it with a "did you mean".
  const ParamSpec* spec = registry.get(e.type).find(param);
  diagram.set_params(block, {{param, evaluate_param(o.value, spec, table)}}, registry);
}

}  // namespace blocksim

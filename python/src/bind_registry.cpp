#include <pybind11/stl.h>

#include "bindings.hpp"
#include "blocksim/describe.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/registry.hpp"

namespace blocksim::python {
namespace {

// One dict per parameter: name, kind, unit, doc, default, allowed ("" for any finite number).
py::list param_rows(const BlockType& t) {
  py::list out;
  for (const auto& s : t.params) {
    py::dict p;
    p["name"] = s.name;
    p["kind"] = to_string(s.kind);
    p["unit"] = s.unit;
    p["doc"] = s.doc;
    p["default"] = from_json(t.defaults[s.name]);
    p["allowed"] = allowed_text(s);
    p["required"] = s.required;
    out.append(p);
  }
  return out;
}

// Everything `describe` prints, as data: blocksim.blocks and describe()'s notebook table use it.
py::dict block_info(const Registry& r, const std::string& type) {
  const BlockType& t = r.get(type);
  py::dict info;
  info["type"] = t.name;
  info["doc"] = t.doc;
  info["aliases"] = r.aliases_of(t.name);
  info["params"] = param_rows(t);
  info["text"] = describe_text(r, t.name);
  py::object inputs = py::none(), outputs = py::none();
  if (const auto b = default_instance(t)) {  // the ports at default parameters
    py::list in, out;
    for (const auto& p : b->inputs()) in.append(py::make_tuple(p.name, p.width, p.optional));
    for (const auto& p : b->outputs())
      out.append(py::make_tuple(p.name, p.width, !p.feedthrough.empty()));
    inputs = in;
    outputs = out;
    info["states"] = b->num_states();
    info["discrete_states"] = b->num_discrete_states();
  }
  info["inputs"] = inputs;
  info["outputs"] = outputs;
  return info;
}

}  // namespace

void bind_registry(py::module_& m) {
  m.def(
      "block_types", [] { return default_registry().names(); }, "names of every block type");
  m.def(
      "describe", [](const std::string& type) { return describe_text(default_registry(), type); },
      py::arg("type"), "a block type's ports and parameters as text");
  m.def(
      "block_info", [](const std::string& type) { return block_info(default_registry(), type); },
      py::arg("type"),
      "a block type's documentation as a dict: type, doc, aliases, params, text, and at default "
      "parameters inputs [(name, width, optional)], outputs [(name, width, feedthrough)], "
      "states, discrete_states (inputs and outputs None when the type has required parameters)");
  m.def(
      "block_params",
      [](const std::string& type) { return param_rows(default_registry().get(type)); },
      py::arg("type"), "the parameter table of a block type");
  m.def("load_plugin", &load_plugin, py::arg("path"),
        "load block types from a plugin library (see docs/custom-blocks.md)");
  m.def("json_schema", [] { return from_json(diagram_json_schema(default_registry())); });
}

}  // namespace blocksim::python

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "blocksim/describe.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/registry.hpp"

namespace blocksim::python {

void bind_registry(py::module_& m) {
  m.def(
      "block_types", [] { return default_registry().names(); }, "names of every block type");
  m.def(
      "describe", [](const std::string& type) { return describe_text(default_registry(), type); },
      py::arg("type"), "a block type's ports and parameters as text");
  m.def(
      "block_params",
      [](const std::string& type) {
        const BlockType& t = default_registry().get(type);
        py::list out;
        for (const auto& s : t.params) {
          py::dict p;
          p["name"] = s.name;
          p["kind"] = to_string(s.kind);
          p["unit"] = s.unit;
          p["doc"] = s.doc;
          p["default"] = from_json(t.defaults[s.name]);
          out.append(p);
        }
        return out;
      },
      py::arg("type"), "the parameter table of a block type");
  m.def("load_plugin", &load_plugin, py::arg("path"),
        "load block types from a plugin library (see docs/custom-blocks.md)");
  m.def("json_schema", [] { return from_json(diagram_json_schema(default_registry())); });
}

}  // namespace blocksim::python

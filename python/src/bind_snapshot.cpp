// Snapshot: a run's complete state (Result.final_state), to continue from or save.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/result.hpp"
#include "blocksim/snapshot.hpp"

namespace blocksim::python {

void bind_snapshot(py::module_& m) {
  py::class_<Snapshot, std::shared_ptr<Snapshot>>(
      m, "Snapshot",
      "A run's complete state at one instant (states, modes, delay histories, sample clocks): "
      "simulate(..., initial_state=snap) continues from it, at its time. Save it with save(), "
      "read it with Snapshot.load(); it fits diagrams of the same structure (parameters may "
      "differ).")
      .def_readonly("t", &Snapshot::t, "the time it was taken at")
      .def_readonly("fingerprint", &Snapshot::fingerprint, "of the diagram's structure")
      .def_property_readonly(
          "states",
          [](const Snapshot& s) {
            py::dict out;
            for (const auto& b : s.blocks)
              if (!b.x.empty()) out[py::str(b.path)] = py::array_t<double>(b.x.size(), b.x.data());
            return out;
          },
          "the continuous states by block path (NumPy arrays: copies)")
      .def_property_readonly(
          "discrete_states",
          [](const Snapshot& s) {
            py::dict out;
            for (const auto& b : s.blocks)
              if (!b.xd.empty())
                out[py::str(b.path)] = py::array_t<double>(b.xd.size(), b.xd.data());
            return out;
          },
          "the discrete states (and modes) by block path")
      .def(
          "save",
          [](const Snapshot& s, py::handle path) { save_snapshot(s, path_from(path, "path")); },
          py::arg("path"), "write it as JSON, whole or not at all")
      .def_static(
          "load",
          [](py::handle path) {
            return std::make_shared<Snapshot>(load_snapshot(path_from(path, "path")));
          },
          py::arg("path"), "read a file written by save() or blocksim run --save-state")
      .def("to_dict", [](const Snapshot& s) { return from_json(snapshot_to_json(s)); })
      .def_static(
          "from_dict",
          [](py::handle d) {
            if (!py::isinstance<py::dict>(d))
              throw ParamError("data",
                               "expected a dict (from Snapshot.to_dict()), got " +
                                   py::str(py::type::of(d).attr("__name__")).cast<std::string>());
            return std::make_shared<Snapshot>(snapshot_from_json(to_json(d), "<dict>"));
          },
          py::arg("data"))
      .def(py::pickle([](const Snapshot& s) { return snapshot_to_json(s).dump(); },
                      [](const std::string& text) {
                        return std::make_shared<Snapshot>(
                            snapshot_from_json(parse_json_text(text, "<pickle>"), "<pickle>"));
                      }))
      .def("__repr__", [](const Snapshot& s) {
        return "<blocksim.Snapshot t = " + format_number(s.t, 17) + ", " +
               std::to_string(s.blocks.size()) + " blocks, fingerprint " + s.fingerprint + ">";
      });
}

}  // namespace blocksim::python

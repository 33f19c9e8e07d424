// Shared declarations of the binding files (one per area) and the Python <-> JSON conversion.
#pragma once

#include <pybind11/pybind11.h>

#include <functional>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/params.hpp"
#include "blocksim/simulator.hpp"

namespace blocksim::python {

namespace py = pybind11;

// Python values (numbers, bools, strings, lists, tuples, dicts, NumPy arrays) as JSON.
Json to_json(py::handle value);
py::object from_json(const Json& value);
// A path argument (str or os.PathLike) as text; a ParamError naming `what` otherwise.
std::string path_from(py::handle path, const char* what);

// Simulation settings from keyword arguments, as in the "simulation" JSON: a value that cannot be
// a setting is a ParamError naming it. Two keys are not settings: "initial_state" (a Snapshot)
// and "x0" ({block: value or sequence}).
// With a model: a snapshot (initial_state) that does not fit it is reported first, before the
// times the snapshot implies are checked.
SimOptions sim_options_from(const py::dict& options, const Model* model = nullptr);
// A diagram compiled for a run's settings (algebraic_loops decides how loops are), the settings
// then checked against it as above.
struct CompiledRun {
  CompiledRun(const Diagram& diagram, const py::dict& settings);
  SimOptions options;
  Model model;
};
// Calls body(options) with the GIL released; on the main thread Ctrl-C stops the runs it makes
// (blocksim.Interrupted), as in simulate().
void run_watched(SimOptions options, const std::function<void(const SimOptions&)>& body);

// Options of a table from keyword arguments (None: the default); unknown names are a ParamError
// listing the known ones.
template <class P>
inline P parse_options(const ParamTable<P>& table, const py::dict& options,
                       const std::string& what) {
  Json j = to_json(options);
  std::string names;
  for (const auto& s : table.specs()) names += (names.empty() ? "" : ", ") + s.name;
  for (auto it = j.begin(); it != j.end();) {
    bool known = false;
    for (const auto& s : table.specs()) known = known || s.name == it.key();
    if (!known) throw ParamError(it.key(), "unknown " + what, "options: " + names);
    it = it->is_null() ? j.erase(it) : std::next(it);
  }
  return table.parse(j);
}

void bind_errors(py::module_& m);
void bind_result(py::module_& m);
void bind_snapshot(py::module_& m);
void bind_block(py::module_& m);
void bind_diagram(py::module_& m);
void bind_design(py::module_& m);
void bind_registry(py::module_& m);
void bind_ensemble(py::module_& m);
void bind_analysis(py::module_& m);

}  // namespace blocksim::python

// Shared declarations of the binding files (one per area) and the Python <-> JSON conversion.
#pragma once

#include <pybind11/pybind11.h>

#include <functional>

#include "blocksim/params.hpp"
#include "blocksim/simulator.hpp"

namespace blocksim::python {

namespace py = pybind11;

// Python values (numbers, bools, strings, lists, tuples, dicts, NumPy arrays) as JSON.
Json to_json(py::handle value);
py::object from_json(const Json& value);

// Simulation settings from keyword arguments, as in the "simulation" JSON: a value that cannot be
// a setting is a ParamError naming it.
SimOptions sim_options_from(const py::dict& options);
// Calls body(options) with the GIL released; on the main thread Ctrl-C stops the runs it makes
// (blocksim.Interrupted), as in simulate().
void run_watched(SimOptions options, const std::function<void(const SimOptions&)>& body);

void bind_errors(py::module_& m);
void bind_result(py::module_& m);
void bind_block(py::module_& m);
void bind_diagram(py::module_& m);
void bind_design(py::module_& m);
void bind_registry(py::module_& m);

}  // namespace blocksim::python

// Shared declarations of the binding files (one per area) and the Python <-> JSON conversion.
#pragma once

#include <pybind11/pybind11.h>

#include "blocksim/params.hpp"

namespace blocksim::python {

namespace py = pybind11;

// Python values (numbers, bools, strings, lists, tuples, dicts, NumPy arrays) as JSON.
Json to_json(py::handle value);
py::object from_json(const Json& value);

void bind_errors(py::module_& m);
void bind_result(py::module_& m);
void bind_block(py::module_& m);
void bind_diagram(py::module_& m);
void bind_design(py::module_& m);
void bind_registry(py::module_& m);

}  // namespace blocksim::python

// blocksim errors as Python exceptions: DiagramError and ParamError are ValueErrors,
// SolverError a RuntimeError that carries the partial result (.result) and the time (.time).
#include "bindings.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/result.hpp"

namespace blocksim::python {

void bind_errors(py::module_& m) {
  static PyObject* base = PyErr_NewException("blocksim._core.Error", PyExc_Exception, nullptr);
  static PyObject* diagram = PyErr_NewException(
      "blocksim._core.DiagramError",
      py::make_tuple(py::handle(base), py::handle(PyExc_ValueError)).release().ptr(), nullptr);
  static PyObject* param = PyErr_NewException(
      "blocksim._core.ParamError",
      py::make_tuple(py::handle(base), py::handle(PyExc_ValueError)).release().ptr(), nullptr);
  static PyObject* solver = PyErr_NewException(
      "blocksim._core.SolverError",
      py::make_tuple(py::handle(base), py::handle(PyExc_RuntimeError)).release().ptr(), nullptr);
  m.add_object("Error", py::handle(base));
  m.add_object("DiagramError", py::handle(diagram));
  m.add_object("ParamError", py::handle(param));
  m.add_object("SolverError", py::handle(solver));

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const SolverError& e) {
      py::object exc =
          py::reinterpret_steal<py::object>(PyObject_CallFunction(solver, "s", e.what()));
      exc.attr("time") = e.time();
      exc.attr("result") = e.partial_result() ? py::cast(Result(*e.partial_result())) : py::none();
      PyErr_SetObject(solver, exc.ptr());
    } catch (const ParamError& e) {
      PyErr_SetString(param, e.what());
    } catch (const DiagramError& e) {
      PyErr_SetString(diagram, e.what());
    } catch (const Error& e) {
      PyErr_SetString(base, e.what());
    }
  });
}

}  // namespace blocksim::python

// blocksim errors as Python exceptions: DiagramError and ParamError are ValueErrors,
// SolverError a RuntimeError that carries the partial result (.result) and the time (.time).
// Interrupted (Ctrl-C during simulate()) is a KeyboardInterrupt, not a blocksim.Error, so
// `except SolverError` or `except Exception` do not swallow it; it carries .result and .time too.
#include "bindings.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/result.hpp"

namespace blocksim::python {
namespace {

void raise_with_result(PyObject* type, const SolverError& e) {
  py::object exc = py::reinterpret_steal<py::object>(PyObject_CallFunction(type, "s", e.what()));
  exc.attr("time") = e.time();
  exc.attr("result") = e.partial_result() ? py::cast(Result(*e.partial_result())) : py::none();
  PyErr_SetObject(type, exc.ptr());
}

}  // namespace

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
  static PyObject* interrupted =
      PyErr_NewException("blocksim._core.Interrupted", PyExc_KeyboardInterrupt, nullptr);
  m.add_object("Error", py::handle(base));
  m.add_object("DiagramError", py::handle(diagram));
  m.add_object("ParamError", py::handle(param));
  m.add_object("SolverError", py::handle(solver));
  m.add_object("Interrupted", py::handle(interrupted));

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Interrupted& e) {
      raise_with_result(interrupted, e);
    } catch (const SolverError& e) {
      raise_with_result(solver, e);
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

// Result: NumPy views onto the C++ buffers (no copies); the arrays keep the Result alive.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/result.hpp"
#include "blocksim/snapshot.hpp"

namespace blocksim::python {
namespace {

// A read-only view: writing to it would change the Result (and every other view of it).
py::array view(const std::vector<double>& data, std::size_t rows, int width, py::handle owner) {
  const auto n = static_cast<py::ssize_t>(rows);
  py::array a = width == 1 ? py::array_t<double>({n}, {sizeof(double)}, data.data(), owner)
                           : py::array_t<double>({n, static_cast<py::ssize_t>(width)},
                                                 {static_cast<py::ssize_t>(width * sizeof(double)),
                                                  static_cast<py::ssize_t>(sizeof(double))},
                                                 data.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::dict stats_dict(const SolverStats& s) {
  py::dict d;
  d["steps"] = s.steps;
  d["rhs_evals"] = s.rhs_evals;
  d["jac_evals"] = s.jac_evals;
  d["root_evals"] = s.root_evals;
  d["error_test_failures"] = s.error_test_failures;
  d["nonlinear_iterations"] = s.nonlinear_iterations;
  d["nonlinear_failures"] = s.nonlinear_failures;
  d["zero_crossings"] = s.zero_crossings;
  d["time_events"] = s.time_events;
  d["sample_hits"] = s.sample_hits;
  d["reinits"] = s.reinits;
  return d;
}

std::vector<std::string> signal_names(const Result& r) {
  std::vector<std::string> names;
  for (const auto& s : r.series) names.push_back(s.name);
  return names;
}

}  // namespace

void bind_result(py::module_& m) {
  m.def(
      "write_file",
      [](py::handle path, const py::bytes& data) {
        const std::string where = path_from(path, "path");
        std::string bytes = data;  // copied with the GIL held
        py::gil_scoped_release release;
        write_text_file(where, bytes);
      },
      py::arg("path"), py::arg("data"),
      "writes `data` as the whole file: to a temporary file beside it, renamed when complete "
      "(blocksim/files.hpp); an Error names the path and the reason, and leaves no file");
  m.def(
      "check_output_path", [](const std::string& path) { check_output_path(path); },
      py::arg("path"), "an Error when `path` cannot be written (checked without opening it)");
  // Whether the engine writes .h5 itself (wheels are built without libhdf5: results.py then
  // writes them through h5py).
  m.attr("has_hdf5") = has_hdf5();
  py::class_<Result>(m, "Result", "Logged signals of a run, as NumPy arrays (views, no copies).")
      .def_property_readonly(
          "t",
          [](py::object self) {
            const Result& r = self.cast<const Result&>();
            return view(r.t, r.t.size(), 1, self);
          },
          "time vector")
      .def(
          "__getitem__",
          [](py::object self, const std::string& name) {
            const Result& r = self.cast<const Result&>();
            const Series& s = r.get(name);
            return view(s.data, r.t.size(), s.width, self);
          },
          py::arg("name"), "signal \"block.port\": shape (n,) or (n, width)")
      .def("__contains__", &Result::has)
      .def("__len__", [](const Result& r) { return r.t.size(); })
      .def("keys", &signal_names, "names of the logged signals")
      .def_property_readonly(
          "stats",
          [](const Result& r) {
            py::dict d = stats_dict(r.stats);
            d["linear_solver"] = r.linear_solver;
            d["jacobian"] = r.jacobian;
            return d;
          },
          "solver statistics (and the linear solver used)")
      .def_property_readonly(
          "events",
          [](const Result& r) {
            py::list out;
            for (const auto& e : r.events) out.append(py::make_tuple(e.t, e.block, e.what));
            return out;
          },
          "events as (t, block, what)")
      .def_readonly("final_state", &Result::final_state,
                    "the run's complete state where it ended (a Snapshot: continue with "
                    "simulate(..., initial_state=r.final_state)); None when the run failed")
      .def_readonly("ok", &Result::ok, "False when the run failed (the data is partial)")
      .def_readonly("error", &Result::error, "the failure's message when not ok")
      .def(
          "at",
          [](const Result& r, const std::string& name, double t, int k) {
            const double eps = r.t.empty() ? 0.0 : 1e-12 * std::max(1.0, std::fabs(r.t.back()));
            if (r.t.empty() || !(t >= r.t.front() - eps && t <= r.t.back() + eps))
              throw py::value_error("t = " + format_number(t, 10) + " is outside the run" +
                                    (r.t.empty() ? std::string(" (no samples)")
                                                 : ", [" + format_number(r.t.front(), 10) + ", " +
                                                       format_number(r.t.back(), 10) + "]"));
            return r.at(name, t, k);
          },
          py::arg("name"), py::arg("t"), py::arg("k") = 0,
          "linear interpolation of element k of a signal at time t (inside the run)")
      .def(
          "__iter__", [](const Result& r) { return py::iter(py::cast(signal_names(r))); },
          "the names of the logged signals, as for a dict")
      .def_property_readonly("signals", &signal_names, "names of the logged signals")
      .def("write_csv", py::overload_cast<const std::string&>(&Result::write_csv, py::const_))
      .def("write", &Result::write,
           "write by extension: .csv, .json, .parquet, .npz or .h5/.hdf5 (HDF5, not compressed)")
      .def("write_hdf5", &Result::write_hdf5, py::arg("path"), py::arg("gzip_level") = 0,
           "write HDF5 datasets t and one per signal, gzip-compressed at gzip_level (1 to 9; "
           "0: not compressed)")
      .def("__repr__", [](const Result& r) {
        std::string s = "<blocksim.Result " + std::to_string(r.t.size()) + " samples";
        if (!r.t.empty())
          s += ", t = [" + std::to_string(r.t.front()) + ", " + std::to_string(r.t.back()) + "]";
        s += ", " + std::to_string(r.series.size()) + " signals, " + std::to_string(r.stats.steps) +
             " steps" + (r.ok ? "" : ", FAILED: " + r.error) + ">";
        return s;
      });
}

}  // namespace blocksim::python

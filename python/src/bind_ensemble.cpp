// Ensembles from Python (blocksim/ensemble.py builds on these): case generation with the
// specified generator, and run_ensemble with the GIL released for the whole ensemble.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <memory>

#include "bindings.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/ensemble/cases.hpp"
#include "blocksim/ensemble/ensemble.hpp"
#include "blocksim/model.hpp"

namespace blocksim::python {
namespace {

py::tuple table_tuple(const CaseTable& t) {
  py::list rows;
  for (const auto& r : t.rows) {
    py::list row;
    for (const auto& v : r) row.append(from_json(v));
    rows.append(row);
  }
  return py::make_tuple(t.names, rows);
}

Axes axes_from(const py::list& axes) {
  Axes out;
  for (auto item : axes) {
    const auto pair = item.cast<py::tuple>();
    std::vector<Json> values;
    for (auto v : pair[1].cast<py::list>()) values.push_back(to_json(v));
    out.emplace_back(pair[0].cast<std::string>(), std::move(values));
  }
  return out;
}

CaseTable table_from(const std::vector<std::string>& names, const py::list& rows) {
  CaseTable t;
  t.names = names;
  t.rows.reserve(rows.size());
  for (auto row : rows) {
    std::vector<Json> r;
    for (auto v : row.cast<py::list>()) r.push_back(to_json(v));
    t.rows.push_back(std::move(r));
  }
  return t;
}

template <class T>
py::array_t<T> array(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict result_dict(const EnsembleResult& r) {
  const auto n = static_cast<py::ssize_t>(r.status.size());
  py::dict d;
  std::vector<std::string> status;
  for (auto s : r.status) status.emplace_back(to_string(s));
  d["status"] = status;
  d["message"] = r.message;
  d["t_fail"] = array(r.t_fail, {n});
  std::vector<bool> recompiled(r.recompiled.begin(), r.recompiled.end());
  d["recompiled"] = recompiled;
  d["steps"] = array(r.steps, {n});
  d["metric_columns"] = r.metric_columns;
  d["metrics"] = array(r.metrics, {n, static_cast<py::ssize_t>(r.metric_columns.size())});
  d["final_columns"] = r.final_columns;
  d["finals"] = array(r.finals, {n, static_cast<py::ssize_t>(r.final_columns.size())});
  d["trace_columns"] = r.trace_columns;
  d["trace_times"] = array(r.trace_times, {static_cast<py::ssize_t>(r.trace_times.size())});
  const auto nt = r.trace_columns.empty() ? 0 : static_cast<py::ssize_t>(r.trace_times.size());
  d["traces"] = array(r.traces, {n, nt, static_cast<py::ssize_t>(r.trace_columns.size())});
  d["interrupted"] = r.interrupted;
  return d;
}

}  // namespace

void bind_ensemble(py::module_& m) {
  m.def(
      "parse_values", [](const std::string& text) { return from_json(Json(parse_values(text))); },
      py::arg("text"), "values of one swept parameter: \"12:22:101\", \"[1, 2]\" or one value");
  m.def(
      "grid_cases", [](const py::list& axes) { return table_tuple(grid(axes_from(axes))); },
      py::arg("axes"), "Cartesian product of [(name, values)], the first slowest: (names, rows)");
  m.def(
      "zip_cases", [](const py::list& axes) { return table_tuple(zip(axes_from(axes))); },
      py::arg("axes"), "case i takes value i of every axis: (names, rows)");
  m.def(
      "sample_cases",
      [](const std::vector<std::pair<std::string, std::string>>& dims, long n, std::uint64_t seed,
         bool lhs) {
        std::vector<std::pair<std::string, Distribution>> ds;
        for (const auto& [name, text] : dims) ds.emplace_back(name, parse_distribution(text));
        return table_tuple(sample(ds, n, seed, lhs ? Sampling::LatinHypercube : Sampling::Random));
      },
      py::arg("dims"), py::arg("n"), py::arg("seed"), py::arg("lhs") = false,
      "n cases from [(name, \"uniform(a, b)\")...] with the specified generator: (names, rows)");
  m.def("ensemble_memory_budget", &ensemble_memory_budget,
        "bytes an ensemble's case table and results may take (estimated before allocating)");
  m.def("set_ensemble_memory_budget", &set_ensemble_memory_budget, py::arg("bytes"));
  m.def(
      "distribution_quantile",
      [](const std::string& text, double u) { return parse_distribution(text).quantile(u); },
      py::arg("distribution"), py::arg("u"), "the inverse CDF of a distribution at u in (0, 1)");
  m.def(
      "run_ensemble",
      [](const Diagram* diagram, py::object doc, const std::string& origin,
         const std::string& base_dir, py::dict options, const std::vector<std::string>& names,
         const py::list& rows, py::dict spec, bool allow_plugins, py::object progress) {
        // The base: the document (diagram parameters can be swept, and nothing but the document
        // travels to Dask workers) or a diagram built in Python (block parameters only).
        DiagramFile f;
        if (!doc.is_none()) {
          LoadOptions lo;
          lo.plugins = allow_plugins ? PluginPolicy::Allow : PluginPolicy::LoadedOnly;
          lo.algebraic_loops = sim_options_from(options).algebraic_loops;  // compiling needs it
          f = load_diagram_json(to_json(doc), origin, base_dir, lo);
        } else if (diagram) {
          f.diagram = *diagram;
        } else {
          throw ParamError("diagram", "give a diagram or its document");
        }
        f.options = sim_options_from(options);
        if (!f.model) f.model = std::make_shared<const Model>(f.diagram, model_options(f.options));
        const CaseTable cases = table_from(names, rows);
        EnsembleSpec s;
        const Json j = to_json(spec);
        s.metrics = j.value("metrics", std::vector<std::string>{});
        s.finals = j.value("finals", std::vector<std::string>{});
        s.traces = j.value("traces", std::vector<std::string>{});
        s.trace_times = j.value("trace_times", std::vector<double>{});
        s.jobs = j.value("jobs", 0);
        if (!s.metrics.empty())  // StepInfo's "final" is required only when something is measured
          s.step = parse_options(StepSpec::table(),
                                 spec.contains("step") ? py::dict(spec["step"]) : py::dict(),
                                 "step metric option");
        // Ctrl-C on the main thread returns the cases done, also when it lands inside the
        // progress callback (a tqdm bar runs Python there after every case).
        auto ctrl_c = std::make_shared<std::atomic<bool>>(false);
        if (!progress.is_none())
          s.progress = [progress, ctrl_c](std::size_t done, std::size_t total, std::size_t) {
            py::gil_scoped_acquire gil;
            try {
              progress(done, total);
            } catch (py::error_already_set& e) {
              if (!e.matches(PyExc_KeyboardInterrupt)) throw;
              *ctrl_c = true;
            }
          };
        EnsembleResult r;
        run_watched(f.options, [&](const SimOptions& o) {
          s.interrupt = [&o, ctrl_c] { return *ctrl_c || (o.interrupt && o.interrupt()); };
          r = run_ensemble(f, cases, s);
        });
        return result_dict(r);
      },
      py::arg("diagram"), py::arg("doc"), py::arg("origin"), py::arg("base_dir"),
      py::arg("options"), py::arg("names"), py::arg("rows"), py::arg("spec"),
      py::arg("allow_plugins") = false, py::arg("progress") = py::none(),
      "runs every case (rows of values for names) on a thread pool: a dict of arrays");
}

}  // namespace blocksim::python

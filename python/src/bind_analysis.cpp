// Linear analysis and trim (blocksim/linearize.hpp, blocksim/trim.hpp): dicts of NumPy arrays
// and names, which blocksim.analysis turns into a control.StateSpace or its own records.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/linearize.hpp"
#include "blocksim/model.hpp"
#include "blocksim/trim.hpp"

namespace blocksim::python {
namespace {

py::array_t<double> matrix(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  py::array_t<double> a({rows, cols});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::dict linear_model_dict(const LinearModel& lm) {
  const std::size_t n = lm.states.size(), mi = lm.inputs.size(), p = lm.outputs.size();
  py::dict out;
  out["A"] = matrix(lm.A, n, n);
  out["B"] = matrix(lm.B, n, mi);
  out["C"] = matrix(lm.C, p, n);
  out["D"] = matrix(lm.D, p, mi);
  out["states"] = lm.states;
  out["inputs"] = lm.inputs;
  out["outputs"] = lm.outputs;
  out["t"] = lm.t;
  out["x"] = lm.x;
  out["dx"] = lm.dx;
  out["u"] = lm.u;
  out["y"] = lm.y;
  out["sample_time"] = lm.sample_time;
  out["method"] = lm.method;
  return out;
}

py::dict trim_dict(const TrimResult& r) {
  py::dict out;
  out["ok"] = r.ok;
  out["message"] = r.message;
  out["iterations"] = r.iterations;
  out["states"] = r.states;
  out["x"] = r.x;
  out["free"] = r.free;
  out["u"] = r.u;
  out["equations"] = r.equations;
  out["residuals"] = r.residuals;
  out["unmet"] = r.unmet;
  out["residual"] = r.residual;
  out["inconsistent"] = r.inconsistent;
  out["start_dx"] = r.start_dx;
  out["operating_point"] = std::const_pointer_cast<Snapshot>(r.operating_point);
  return out;
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def(
      "linearize",
      [](const Diagram& d, const std::vector<std::string>& inputs,
         const std::vector<std::string>& outputs, py::dict options, bool at_start,
         const std::vector<std::string>& open, int pade, double sample_time,
         const std::string& method) {
        const CompiledRun c(d, options);
        LinearizeOptions how;
        how.open = open;
        how.pade_order = pade;
        how.sample_time = sample_time;
        how.method = method;
        how.at_start = at_start;
        LinearModel lm;
        run_watched(c.options,
                    [&](const SimOptions& o) { lm = linearize(c.model, inputs, outputs, o, how); });
        return linear_model_dict(lm);
      },
      py::arg("diagram"), py::arg("inputs"), py::arg("outputs"), py::arg("options"),
      py::arg("at_start"), py::arg("open") = std::vector<std::string>{}, py::arg("pade") = 0,
      py::arg("sample_time") = 0.0, py::arg("method") = "zoh",
      "-> dict of A, B, C, D (NumPy), names, the point (blocksim/linearize.hpp)");
  m.def(
      "trim",
      [](const Diagram& d, const std::vector<std::pair<std::string, double>>& targets,
         const std::vector<std::string>& free, py::dict options, double tolerance,
         int max_iterations, const std::vector<std::pair<std::string, double>>& derivatives) {
        const CompiledRun c(d, options);
        TrimOptions t;
        t.targets = targets;
        t.free = free;
        t.derivatives = derivatives;
        t.tolerance = tolerance;
        t.max_iterations = max_iterations;
        TrimResult r;
        run_watched(c.options, [&](const SimOptions& o) { r = trim(c.model, t, o); });
        return trim_dict(r);
      },
      py::arg("diagram"), py::arg("targets"), py::arg("free"), py::arg("options"),
      py::arg("tolerance") = 1e-10, py::arg("max_iterations") = 100,
      py::arg("derivatives") = std::vector<std::pair<std::string, double>>{},
      "-> dict: ok, message, states, x, free, u, equations, residuals, unmet, inconsistent, "
      "start_dx, operating_point");
}

}  // namespace blocksim::python

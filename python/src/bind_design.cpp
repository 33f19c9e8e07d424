// Control-design tools (design/include/blocksim/design/, the blocksim_design library): step
// metrics, second-order identification, the SMC designs and deovershoot. Models, designs, metrics
// and reports travel as dicts (the JSON views of the C++ structs), options as dicts parsed by the
// options tables, samples as NumPy arrays. The Python conveniences are in blocksim/design.py.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "blocksim/design/deovershoot.hpp"
#include "blocksim/design/options.hpp"
#include "blocksim/design/second_order.hpp"
#include "blocksim/design/smc_design.hpp"
#include "blocksim/design/step_metrics.hpp"

namespace blocksim::python {
namespace {

using Samples = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<double> to_vector(const Samples& a, const char* name) {
  if (a.ndim() != 1)
    throw ParamError(name, "must be one-dimensional, got " + std::to_string(a.ndim()) + " dims");
  return std::vector<double>(a.data(), a.data() + a.size());
}

double number(const Json& j, const char* key, const char* what) {
  if (!j.contains(key) || !j[key].is_number())
    throw ParamError(key, std::string("missing or not a number in the ") + what);
  return j[key].get<double>();
}

// {"zeta": .., "w_n": .., "t_d": ..(optional)}, as identify_from_overshoot returns it.
SecondOrderModel model_from(py::handle h) {
  const Json j = to_json(h);
  if (!j.is_object())
    throw ParamError("model", "must be a dict {\"zeta\": ..., \"w_n\": ..., \"t_d\": ...}");
  SecondOrderModel m;
  m.zeta = number(j, "zeta", "model");
  m.w_n = number(j, "w_n", "model");
  m.t_d = j.contains("t_d") ? number(j, "t_d", "model") : 0.0;
  return m;
}

Interval interval_from(py::handle h, const char* name) {
  const Json j = to_json(h);
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw ParamError(name, "must be a pair (low, high)");
  return {j[0].get<double>(), j[1].get<double>()};
}

// An options table as a list of dicts {name, kind, unit, doc, required, default, flag}, and as
// the Markdown list of docs/design-tools.md.
template <class P>
py::tuple describe_options(const ParamTable<P>& table) {
  const Json defaults = table.to_json(P{});
  Json list = Json::array();
  for (const auto& s : table.specs())
    list.push_back({{"name", s.name},
                    {"kind", to_string(s.kind)},
                    {"unit", s.unit},
                    {"doc", s.doc},
                    {"required", s.required},
                    {"default", defaults.at(s.name)},
                    {"flag", option_flag(s, defaults)}});
  return py::make_tuple(from_json(list), options_markdown(table.specs(), defaults));
}

// Keyword arguments through a table; None means "the default". `what`: "deovershoot option".

DiagramFile file_from(const Diagram& d, const py::dict& options, const py::dict& info) {
  DiagramFile f;
  f.diagram = d;
  f.options = sim_options_from(options);
  const Json i = to_json(info);
  if (i.contains("description") && i["description"].is_string())
    f.description = i["description"].get<std::string>();
  if (i.contains("metadata")) f.metadata = i["metadata"];
  if (i.contains("parameters") && i["parameters"].is_object()) f.parameters = i["parameters"];
  if (i.contains("plugins") && i["plugins"].is_array())
    for (const auto& p : i["plugins"]) f.plugins.push_back(p.get<std::string>());
  return f;
}

}  // namespace

void bind_design(py::module_& m) {
  m.def(
      "identify_from_overshoot",
      [](double overshoot, double t_peak, double dead_time) {
        return from_json(to_json(identify_from_overshoot(overshoot, t_peak, dead_time)));
      },
      py::arg("overshoot"), py::arg("t_peak"), py::arg("dead_time") = 0.0,
      "eq. (3): {zeta, w_n, t_d} from the overshoot (a fraction) and the peak time (from the "
      "step; the dead time is subtracted)");
  m.def(
      "fit_second_order",
      [](const Samples& t, const Samples& y, double final, double t_step, bool fit_delay,
         double initial) {
        const auto tv = to_vector(t, "t"), yv = to_vector(y, "y");
        SecondOrderFit fit;
        {
          py::gil_scoped_release release;
          fit = fit_second_order(tv, yv, final, t_step, fit_delay, initial);
        }
        return from_json(to_json(fit));
      },
      py::arg("t"), py::arg("y"), py::arg("final"), py::arg("t_step") = 0.0,
      py::arg("fit_delay") = false, py::arg("initial") = 0.0,
      "least-squares fit of (zeta, w_n[, t_d]) to a sampled step response: {zeta, w_n, t_d, rms, "
      "samples, iterations, converged, start}");
  m.def(
      "design_smc",
      [](py::handle model, double settling_time, double disturbance_bound, double boundary) {
        return from_json(
            to_json(design_smc(model_from(model), settling_time, disturbance_bound, boundary)));
      },
      py::arg("model"), py::arg("settling_time"), py::arg("disturbance_bound"), py::arg("boundary"),
      "SlidingModeController design (eq. 12): {params, lambda, rho, boundary, tau, layer_gain, "
      "error_bound, reaching_rate, disturbance_bound}; params are the block's parameters");
  m.def(
      "design_delay_robust_smc",
      [](py::object w_n, py::object zeta, double lambda, double eta, double boundary,
         py::object models) {
        if (!models.is_none()) {
          if (!w_n.is_none() || !zeta.is_none())
            throw ParamError("models", "give either models or the w_n and zeta intervals");
          std::vector<SecondOrderModel> ms;
          for (auto item : models) ms.push_back(model_from(item));
          return from_json(to_json(design_delay_robust_smc(ms, lambda, eta, boundary)));
        }
        if (w_n.is_none() || zeta.is_none())
          throw ParamError("w_n", "give the w_n and zeta intervals, or models");
        return from_json(to_json(design_delay_robust_smc(
            interval_from(w_n, "w_n"), interval_from(zeta, "zeta"), lambda, eta, boundary)));
      },
      py::arg("w_n") = py::none(), py::arg("zeta") = py::none(), py::kw_only(), py::arg("lambda_"),
      py::arg("eta"), py::arg("boundary"), py::arg("models") = py::none(),
      "DelayRobustSMC design (Section 2.3) from intervals (low, high) of w_n and zeta, or from a "
      "list of identified models: {params, w_n_nominal, zeta_nominal, beta, t_d}");
  m.def(
      "measure_step",
      [](const Diagram& d, py::dict options, const std::string& signal, py::dict spec) {
        const StepSpec sp = parse_options(StepSpec::table(), spec, "stepinfo option");
        StepMetrics out;
        run_watched(sim_options_from(options),
                    [&](const SimOptions& o) { out = measure_step(d, o, signal, sp); });
        return from_json(to_json(out));
      },
      py::arg("diagram"), py::arg("options"), py::arg("signal"), py::arg("spec"),
      "step metrics of a signal (design/include/blocksim/design/step_metrics.hpp): a dict");
  m.def(
      "identify",
      [](const Diagram& d, py::dict options, const std::string& signal, py::dict spec,
         py::dict identify_options) {
        const StepSpec sp = parse_options(StepSpec::table(), spec, "stepinfo option");
        const IdentifyOptions io =
            parse_options(IdentifyOptions::table(), identify_options, "identify option");
        Identification out;
        run_watched(sim_options_from(options),
                    [&](const SimOptions& o) { out = identify(d, o, signal, sp, io); });
        return from_json(to_json(out));
      },
      py::arg("diagram"), py::arg("options"), py::arg("signal"), py::arg("spec"),
      py::arg("identify_options") = py::dict(),
      "step metrics, eq. (3) and the least-squares fit of a signal: {metrics, eq3, fit}");
  m.def(
      "deovershoot",
      [](const Diagram& d, py::dict sim, py::dict info, const std::string& reference,
         const std::string& output, py::dict options) {
        const DeovershootOptions o =
            parse_options(DeovershootOptions::table(), options, "deovershoot option");
        DiagramFile f = file_from(d, sim, info);
        DiagramFile g;
        DeovershootReport rep;
        run_watched(f.options, [&](const SimOptions& so) {
          f.options = so;
          g = deovershoot(f, reference, output, o, &rep);
        });
        g.options.interrupt = nullptr;
        py::dict new_info;
        new_info["description"] = g.description;
        new_info["metadata"] = from_json(g.metadata);
        new_info["plugins"] = g.plugins;
        return py::make_tuple(std::move(g.diagram),
                              from_json(sim_option_table().to_json(g.options)), new_info,
                              from_json(to_json(rep)));
      },
      py::arg("diagram"), py::arg("options"), py::arg("info"), py::arg("reference"),
      py::arg("output"), py::arg("deovershoot_options") = py::dict(),
      "cascade an SMC in front of a PID loop: -> (new Diagram, its options, info, report dict)");
  m.def(
      "diagram_file_json",
      [](const Diagram& d, py::dict options, py::dict info) {
        return from_json(diagram_file_to_json(file_from(d, options, info)));
      },
      py::arg("diagram"), py::arg("options"), py::arg("info"),
      "the diagram with its options, description, plugins and metadata as a JSON dict");
  m.def("stepinfo_options", [] { return describe_options(StepSpec::table()); });
  m.def("identify_options", [] { return describe_options(IdentifyOptions::table()); });
  m.def("deovershoot_options", [] { return describe_options(DeovershootOptions::table()); });
}

}  // namespace blocksim::python

// Control-design tools (core/include/blocksim/control_design.hpp): second-order identification,
// the SMC designs and deovershoot. Models, designs and reports travel as dicts (the JSON views
// of the C++ structs); samples as NumPy arrays. The Python conveniences are in blocksim/design.py.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "blocksim/control_design.hpp"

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

DeovershootOptions options_from(const Json& o) {
  DeovershootOptions out;
  for (auto it = o.begin(); it != o.end(); ++it) {
    const std::string& k = it.key();
    const Json& v = it.value();
    auto num = [&] {
      if (!v.is_number()) throw ParamError(k, "must be a number");
      return v.get<double>();
    };
    auto str = [&] {
      if (!v.is_string()) throw ParamError(k, "must be a string (a signal or block name)");
      return v.get<std::string>();
    };
    if (k == "output_derivative")
      out.output_derivative = v.is_null() ? "" : str();
    else if (k == "loop_input")
      out.loop_input = v.is_null() ? "" : str();
    else if (k == "smc_name")
      out.smc_name = str();
    else if (k == "dead_time")
      out.dead_time = num();
    else if (k == "settling_ratio")
      out.settling_ratio = num();
    else if (k == "disturbance_fraction")
      out.disturbance_fraction = num();
    else if (k == "boundary")
      out.boundary = v.is_null() ? std::optional<double>() : std::optional<double>(num());
    else if (k == "boundary_fraction")
      out.boundary_fraction = num();
    else if (k == "fit" && v.is_boolean())
      out.fit = v.get<bool>();
    else if (k == "fit")
      throw ParamError(k, "must be True or False");
    else
      throw ParamError(k, "unknown deovershoot option",
                       "options: output_derivative, loop_input, smc_name, dead_time, "
                       "settling_ratio, disturbance_fraction, boundary, boundary_fraction, fit");
  }
  return out;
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
      "deovershoot",
      [](py::dict doc, const std::string& reference, const std::string& output, py::dict options,
         const std::string& base_dir) {
        const Json d = to_json(doc);
        const DeovershootOptions o = options_from(to_json(options));
        Json out;
        DeovershootReport rep;
        {
          py::gil_scoped_release release;
          const DiagramFile f = load_diagram_json(d, "<dict>", base_dir);
          out = deovershoot(f, reference, output, o, &rep);
        }
        return py::make_tuple(from_json(out), from_json(to_json(rep)));
      },
      py::arg("doc"), py::arg("reference"), py::arg("output"), py::arg("options") = py::dict(),
      py::arg("base_dir") = ".",
      "cascade an SMC in front of a PID loop: -> (new diagram dict, report dict)");
}

}  // namespace blocksim::python

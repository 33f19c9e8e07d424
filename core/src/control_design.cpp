#include "blocksim/control_design.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "blocksim/errors.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/simulator.hpp"

namespace blocksim {
namespace {

std::string num(double x) { return format_number(x, 10); }

std::string unique_name(const Diagram& d, const std::string& base) {
  if (!d.has_block(base)) return base;
  for (int k = 2;; ++k) {
    const std::string name = base + "_" + std::to_string(k);
    if (!d.has_block(name)) return name;
  }
}

std::string dir_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// The block's canonical parameters (defaults filled in, values checked by its table).
Json block_params(const std::string& type, const Json& params) {
  return default_registry().get(type).normalize(params);
}

double number_param(const BlockEntry& e, const char* name) {
  const Json& v = e.params.at(name);
  if (v.is_number()) return v.get<double>();
  throw ParamError(name, "of block \"" + e.name + "\" must be a finite number");
}

// --- the second-order step response and its derivatives ---

struct Shape {
  double h = 0;         // unit step response
  double dh_dtau = 0;   // d h / d tau
  double dh_dzeta = 0;  // d h / d zeta at fixed w_n tau
};

// With x = w_n tau, b = sqrt(1 - zeta^2):
//   h        = 1 - e^{-zeta x} (cos bx + zeta / b sin bx)
//   dh/dtau  = (w_n / b) e^{-zeta x} sin bx
//   dh/dw_n  = (tau / w_n) dh/dtau            (h depends on w_n through x only)
//   dh/dzeta = e^{-zeta x} (x cos bx - sin(bx) / b) / b^2
Shape shape(double zeta, double w_n, double tau) {
  Shape s;
  if (!(tau > 0)) return s;
  const double b = std::sqrt(1 - zeta * zeta), x = w_n * tau, bx = b * x;
  const double ex = std::exp(-zeta * x), c = std::cos(bx), sn = std::sin(bx);
  s.h = 1 - ex * (c + zeta / b * sn);
  s.dh_dtau = w_n / b * ex * sn;
  s.dh_dzeta = ex * (x * c - sn / b) / (b * b);
  return s;
}

// x in (0, pi / b) where the unit-w_n response reaches `level` (h rises monotonically there).
double normalized_crossing(double zeta, double level) {
  const double b = std::sqrt(1 - zeta * zeta);
  double lo = 0, hi = M_PI / b;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (shape(zeta, 1.0, mid).h < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void check_model(const SecondOrderModel& m) {
  if (!(m.w_n > 0) || !std::isfinite(m.w_n))
    throw ParamError("w_n", "must be > 0, got " + num(m.w_n));
  if (!(m.zeta >= 0) || !std::isfinite(m.zeta))
    throw ParamError("zeta", "must be >= 0, got " + num(m.zeta));
}

}  // namespace

// --- JSON views ---

Json to_json(const StepMetrics& m) {
  return {{"overshoot", m.overshoot},
          {"overshoot_percent", 100 * m.overshoot},
          {"peak", m.peak},
          {"t_peak", m.t_peak},
          {"rise_time", m.rise_time},
          {"settling_2", m.settling_2},
          {"settling_5", m.settling_5},
          {"undershoot", m.undershoot},
          {"steady_error", m.steady_error},
          {"settled_2", m.settled_2},
          {"settled_5", m.settled_5},
          {"final", m.final_value},
          {"initial", m.initial_value},
          {"t_step", m.t_step},
          {"t_end", m.t_end}};
}

Json to_json(const SecondOrderModel& m) {
  return {{"zeta", m.zeta}, {"w_n", m.w_n}, {"t_d", m.t_d}};
}

Json to_json(const SecondOrderFit& f) {
  Json j = to_json(f.model);
  j["rms"] = f.rms;
  j["samples"] = f.samples;
  j["iterations"] = f.iterations;
  j["converged"] = f.converged;
  j["start"] = to_json(f.start);
  return j;
}

Json to_json(const SmcDesign& d) {
  return {{"params", d.params},
          {"lambda", d.lambda},
          {"rho", d.rho},
          {"boundary", d.boundary},
          {"tau", d.tau},
          {"layer_gain", param_value::from_number(d.layer_gain)},
          {"error_bound", d.error_bound},
          {"reaching_rate", d.reaching_rate},
          {"disturbance_bound", d.disturbance_bound}};
}

Json to_json(const DelayRobustDesign& d) {
  return {{"params", d.params},
          {"w_n_nominal", d.w_n_nominal},
          {"zeta_nominal", d.zeta_nominal},
          {"beta", d.beta},
          {"t_d", Json::array({d.t_d.lo, d.t_d.hi})}};
}

Json to_json(const DeovershootReport& r) {
  Json j = {{"reference", r.reference},
            {"loop_input", r.loop_input},
            {"output", r.output},
            {"output_derivative", r.output_derivative},
            {"smc_block", r.smc_block},
            {"step", {{"initial", r.step_initial}, {"final", r.step_final}, {"time", r.t_step}}},
            {"before", to_json(r.before)},
            {"after", to_json(r.after)},
            {"model", to_json(r.model)},
            {"design", to_json(r.design)}};
  j["fit"] = r.fit ? to_json(*r.fit) : Json(nullptr);
  return j;
}

// --- Step metrics ---

StepMetrics measure_step(const DiagramFile& f, const std::string& signal, const StepSpec& spec,
                         Result* result) {
  const std::string sig = f.diagram.port_name(f.diagram.output_ref(signal), true);
  const std::string dsig = spec.derivative.empty()
                               ? ""
                               : f.diagram.port_name(f.diagram.output_ref(spec.derivative), true);
  const Json params = block_params("StepInfo", {{"final", spec.final_value},
                                                {"initial", spec.initial_value},
                                                {"t_step", spec.t_step},
                                                {"band_2", spec.band_2},
                                                {"band_5", spec.band_5},
                                                {"rise_low", spec.rise_low},
                                                {"rise_high", spec.rise_high}});
  Json doc = diagram_to_json(f.diagram, &f.options, f.description);
  const std::string name = unique_name(f.diagram, "stepinfo");
  doc["blocks"].push_back({{"name", name}, {"type", "StepInfo"}, {"params", params}});
  doc["connections"].push_back(Json::array({sig, name + ".u"}));
  if (!dsig.empty()) doc["connections"].push_back(Json::array({dsig, name + ".u_dot"}));
  if (doc["simulation"].contains("log")) {
    doc["simulation"]["log"].push_back(sig);
    doc["simulation"]["log"].push_back(name);
  }
  const DiagramFile g =
      load_diagram_json(doc, f.path.empty() ? "<step metrics>" : f.path, dir_of(f.path));
  Result r = simulate(g.diagram, g.options);
  auto last = [&](const char* port) { return r.column(name + "." + port).back(); };
  StepMetrics m;
  m.overshoot = last("overshoot");
  m.peak = last("peak");
  m.t_peak = last("t_peak");
  m.rise_time = last("rise_time");
  m.settling_2 = last("settling_2");
  m.settling_5 = last("settling_5");
  m.undershoot = last("undershoot");
  m.steady_error = last("steady_error");
  const double size = std::fabs(spec.final_value - spec.initial_value);
  m.settled_2 = std::fabs(m.steady_error) <= spec.band_2 * size;
  m.settled_5 = std::fabs(m.steady_error) <= spec.band_5 * size;
  m.final_value = spec.final_value;
  m.initial_value = spec.initial_value;
  m.t_step = spec.t_step;
  m.t_end = r.t.back();
  if (result) *result = std::move(r);
  return m;
}

// --- Identification ---

double second_order_step(const SecondOrderModel& m, double t) {
  return shape(m.zeta, m.w_n, t - m.t_d).h;
}

SecondOrderModel identify_from_overshoot(double mp, double t_peak, double dead_time) {
  if (!(mp > 0 && mp < 1))
    throw ParamError("overshoot", "must be in (0, 1) (a fraction: 0.1 is 10 %), got " + num(mp),
                     "eq. (3) identifies an underdamped response, one that overshoots");
  if (!std::isfinite(dead_time) || dead_time < 0)
    throw ParamError("dead_time", "must be >= 0, got " + num(dead_time));
  if (!(t_peak > dead_time) || !std::isfinite(t_peak))
    throw ParamError("t_peak",
                     "must be greater than dead_time = " + num(dead_time) + ", got " + num(t_peak),
                     "the peak time is measured from the step");
  const double l = std::log(mp);
  SecondOrderModel m;
  m.zeta = -l / std::sqrt(M_PI * M_PI + l * l);
  m.w_n = M_PI / ((t_peak - dead_time) * std::sqrt(1 - m.zeta * m.zeta));
  m.t_d = dead_time;
  return m;
}

SecondOrderFit fit_second_order(const std::vector<double>& t, const std::vector<double>& y,
                                double final_value, double t_step, bool fit_delay,
                                double initial_value) {
  if (t.size() != y.size())
    throw ParamError("y", "must have as many samples as t (" + std::to_string(t.size()) +
                              "), got " + std::to_string(y.size()));
  const double delta = final_value - initial_value;
  if (!(delta != 0) || !std::isfinite(delta))
    throw ParamError("final", "must differ from initial = " + num(initial_value));
  const double s = delta > 0 ? 1.0 : -1.0;
  std::vector<double> tt, yy;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_step) {
      if (!std::isfinite(t[i]) || !std::isfinite(y[i]))
        throw ParamError("y", "sample " + std::to_string(i) + " is not finite");
      tt.push_back(t[i] - t_step);
      yy.push_back(y[i]);
    }
  const int n = static_cast<int>(tt.size());
  if (n < 4)
    throw ParamError("t", "needs at least 4 samples at or after t_step = " + num(t_step) +
                              ", got " + std::to_string(n));

  // Start: eq. (3) on the largest sample.
  int imax = 0;
  for (int i = 1; i < n; ++i)
    if (s * yy[i] > s * yy[imax]) imax = i;
  const double mp = s * (yy[imax] - final_value) / std::fabs(delta);
  if (!(mp > 0))
    throw ParamError("y", "the response does not overshoot final = " + num(final_value),
                     "the underdamped second-order model needs an overshoot");
  if (!(mp < 1))
    throw ParamError("y", "the overshoot is " + num(100 * mp) + " %, not below 100 %",
                     "the underdamped second-order model has 0 < M_p < 1");
  SecondOrderModel start = identify_from_overshoot(mp, tt[imax]);
  if (fit_delay) {
    // t_peak = t_d + pi / (w_n b) and t_10 = t_d + x_10 / w_n: both unknowns from two times.
    const double level = 0.1;
    double t10 = -1;
    for (int i = 1; i <= imax; ++i) {
      const double a = s * (yy[i - 1] - initial_value) / std::fabs(delta);
      const double b = s * (yy[i] - initial_value) / std::fabs(delta);
      if (a < level && b >= level) {
        t10 = tt[i - 1] + (level - a) / (b - a) * (tt[i] - tt[i - 1]);
        break;
      }
    }
    const double x10 = normalized_crossing(start.zeta, level);
    const double xp = M_PI / std::sqrt(1 - start.zeta * start.zeta);
    if (t10 > 0 && tt[imax] > t10) {
      const double w_n = (xp - x10) / (tt[imax] - t10);
      const double t_d = t10 - x10 / w_n;
      if (w_n > 0 && t_d > 0) {
        start.w_n = w_n;
        start.t_d = t_d;
      }
    }
  }

  const int np = fit_delay ? 3 : 2;
  auto residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd* jac) {
    const double zeta = p[0], w_n = p[1], t_d = fit_delay ? p[2] : 0.0;
    r.resize(n);
    if (jac) jac->resize(n, np);
    for (int i = 0; i < n; ++i) {
      const double tau = tt[i] - t_d;
      const Shape sh = shape(zeta, w_n, tau);
      r[i] = initial_value + delta * sh.h - yy[i];
      if (!jac) continue;
      (*jac)(i, 0) = delta * sh.dh_dzeta;
      (*jac)(i, 1) = tau > 0 ? delta * sh.dh_dtau * tau / w_n : 0.0;
      if (fit_delay) (*jac)(i, 2) = -delta * sh.dh_dtau;
    }
    return r.squaredNorm();
  };
  auto valid = [&](const Eigen::VectorXd& p) {
    return p[0] > 0 && p[0] < 1 && p[1] > 0 && std::isfinite(p[1]) && (!fit_delay || p[2] >= 0);
  };

  Eigen::VectorXd p(np);
  p[0] = start.zeta;
  p[1] = start.w_n;
  if (fit_delay) p[2] = start.t_d;
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd jac;
  double cost = residuals(p, r, &jac);
  double mu = 1e-3;
  SecondOrderFit out;
  out.start = start;
  out.samples = n;
  const double scale[3] = {1.0, start.w_n, 1.0 / start.w_n};  // typical sizes, for the step test
  for (int it = 0; it < 500 && !out.converged; ++it) {
    const Eigen::MatrixXd a = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    bool accepted = false;
    while (mu < 1e20) {
      Eigen::MatrixXd m = a;
      for (int k = 0; k < np; ++k) m(k, k) += mu * std::max(a(k, k), 1e-300);
      const Eigen::VectorXd step = m.ldlt().solve(-g);
      Eigen::VectorXd trial = p + step;
      if (fit_delay && trial[2] < 0) trial[2] = 0;  // t_d >= 0: project
      if (!valid(trial) || !step.allFinite()) {
        mu *= 4;
        continue;
      }
      const double c = residuals(trial, r_new, nullptr);
      if (!(c < cost)) {
        mu *= 4;
        continue;
      }
      double rel = 0;
      for (int k = 0; k < np; ++k)
        rel = std::max(rel, std::fabs(trial[k] - p[k]) / (std::fabs(p[k]) + 1e-3 * scale[k]));
      p = trial;
      cost = residuals(p, r, &jac);
      mu = std::max(mu / 3, 1e-12);
      accepted = true;
      out.iterations = it + 1;
      if (rel < 1e-12) out.converged = true;
      break;
    }
    // No step decreases the cost any more: a minimum to machine precision.
    if (!accepted) {
      out.converged = out.iterations > 0 || cost <= 1e-28 * delta * delta * n;
      break;
    }
  }
  out.model.zeta = p[0];
  out.model.w_n = p[1];
  out.model.t_d = fit_delay ? p[2] : 0.0;
  out.rms = std::sqrt(cost / n);
  return out;
}

// --- Sliding-mode designs ---

SmcDesign design_smc(const SecondOrderModel& m, double t_s, double v, double boundary) {
  check_model(m);
  if (!(t_s > 0) || !std::isfinite(t_s))
    throw ParamError("settling_time", "must be > 0, got " + num(t_s));
  if (!(v >= 0) || !std::isfinite(v))
    throw ParamError("disturbance_bound", "must be >= 0, got " + num(v),
                     "a bound on |v|, the unknown input in units of u");
  if (!(boundary >= 0) || !std::isfinite(boundary))
    throw ParamError("boundary", "must be >= 0 (0: the ideal sign), got " + num(boundary));
  SmcDesign d;
  d.disturbance_bound = v;
  d.lambda = std::log(50.0) / t_s;
  d.rho = 1.1 * v;
  d.boundary = boundary;
  const double w2 = m.w_n * m.w_n;
  d.layer_gain = boundary > 0 ? w2 * d.rho / boundary : kInfinity;
  d.tau = 0.1 / std::max(m.w_n, d.lambda);
  if (boundary > 0 && d.rho > 0) d.tau = std::min(d.tau, 0.3 / d.layer_gain);
  d.error_bound = boundary / d.lambda;
  d.reaching_rate = w2 * (d.rho - v);
  d.params = block_params("SlidingModeController", {{"w_n", m.w_n},
                                                    {"zeta", m.zeta},
                                                    {"lambda", d.lambda},
                                                    {"rho", d.rho},
                                                    {"boundary", d.boundary},
                                                    {"tau", d.tau}});
  return d;
}

DelayRobustDesign design_delay_robust_smc(Interval w_n, Interval zeta, double lambda, double eta,
                                          double boundary) {
  if (!(w_n.lo > 0) || !(w_n.hi >= w_n.lo) || !std::isfinite(w_n.hi))
    throw ParamError("w_n", "must be an interval 0 < w_n1 <= w_n2, got [" + num(w_n.lo) + ", " +
                                num(w_n.hi) + "]");
  if (!(zeta.lo >= 0) || !(zeta.hi >= zeta.lo) || !(zeta.hi < 1))
    throw ParamError("zeta", "must be an interval 0 <= zeta_1 <= zeta_2 < 1, got [" + num(zeta.lo) +
                                 ", " + num(zeta.hi) + "]");
  if (!(lambda > 0) || !std::isfinite(lambda))
    throw ParamError("lambda", "must be > 0, got " + num(lambda));
  if (!(eta > 0) || !std::isfinite(eta)) throw ParamError("eta", "must be > 0, got " + num(eta));
  if (!(boundary >= 0) || !std::isfinite(boundary))
    throw ParamError("boundary", "must be >= 0 (0: the ideal sign), got " + num(boundary));
  DelayRobustDesign d;
  d.w_n_nominal = std::sqrt(w_n.lo * w_n.hi);
  d.zeta_nominal = std::sqrt(zeta.lo * zeta.hi);
  d.beta = w_n.hi / w_n.lo;
  d.params = block_params("DelayRobustSMC", {{"w_n1", w_n.lo},
                                             {"w_n2", w_n.hi},
                                             {"zeta_1", zeta.lo},
                                             {"zeta_2", zeta.hi},
                                             {"lambda", lambda},
                                             {"eta", eta},
                                             {"boundary", boundary}});
  return d;
}

DelayRobustDesign design_delay_robust_smc(const std::vector<SecondOrderModel>& models,
                                          double lambda, double eta, double boundary) {
  if (models.empty()) throw ParamError("models", "needs at least one identified model");
  Interval w{models[0].w_n, models[0].w_n}, z{models[0].zeta, models[0].zeta};
  Interval td{models[0].t_d, models[0].t_d};
  for (const auto& m : models) {
    check_model(m);
    w = {std::min(w.lo, m.w_n), std::max(w.hi, m.w_n)};
    z = {std::min(z.lo, m.zeta), std::max(z.hi, m.zeta)};
    td = {std::min(td.lo, m.t_d), std::max(td.hi, m.t_d)};
  }
  DelayRobustDesign d = design_delay_robust_smc(w, z, lambda, eta, boundary);
  d.t_d = td;
  return d;
}

// --- deovershoot ---

Json deovershoot(const DiagramFile& f, const std::string& reference_block,
                 const std::string& output_signal, const DeovershootOptions& o,
                 DeovershootReport* report) {
  const Diagram& dg = f.diagram;
  const BlockEntry& ref = dg.entry(reference_block);
  if (ref.type != "Step")
    throw ParamError(
        "reference", "block \"" + reference_block + "\" is a " + ref.type + ", not a Step",
        "deovershoot needs the loop's step reference: its final - initial is the step");
  if (!(o.settling_ratio > 0) || !std::isfinite(o.settling_ratio))
    throw ParamError("settling_ratio", "must be > 0, got " + num(o.settling_ratio));
  if (!(o.disturbance_fraction >= 0) || !std::isfinite(o.disturbance_fraction))
    throw ParamError("disturbance_fraction", "must be >= 0, got " + num(o.disturbance_fraction));
  if (o.boundary && (!(*o.boundary >= 0) || !std::isfinite(*o.boundary)))
    throw ParamError("boundary", "must be >= 0 (0: the ideal sign), got " + num(*o.boundary));
  if (!o.boundary && (!(o.boundary_fraction > 0) || !std::isfinite(o.boundary_fraction)))
    throw ParamError("boundary_fraction", "must be > 0, got " + num(o.boundary_fraction));
  if (!is_valid_block_name(o.smc_name))
    throw ParamError("smc_name", "\"" + o.smc_name + "\" is not a valid block name",
                     "letters, digits and _, not starting with a digit");

  DeovershootReport rep;
  rep.reference = reference_block;
  rep.step_initial = number_param(ref, "initial");
  rep.step_final = number_param(ref, "final");
  rep.t_step = number_param(ref, "time");
  const double size = std::fabs(rep.step_final - rep.step_initial);
  if (!(size > 0)) throw ParamError("reference", "the Step \"" + reference_block + "\" is flat");
  rep.output = dg.port_name(dg.output_ref(output_signal), true);
  if (!o.output_derivative.empty())
    rep.output_derivative = dg.port_name(dg.output_ref(o.output_derivative), true);

  // The inputs the reference drives; one of them is the loop's reference input.
  const std::string ref_out = dg.port_name({reference_block, 0}, true);
  std::vector<std::string> driven;
  for (const auto& c : dg.connections())
    if (c.from.block == reference_block) driven.push_back(dg.port_name(c.to, false));
  auto list = [&] {
    std::string s;
    for (const auto& x : driven) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? std::string("none") : s;
  };
  if (!o.loop_input.empty()) {
    rep.loop_input = dg.port_name(dg.input_ref(o.loop_input), false);
    if (std::find(driven.begin(), driven.end(), rep.loop_input) == driven.end())
      throw ParamError("loop_input",
                       "\"" + rep.loop_input + "\" is not driven by \"" + ref_out + "\"",
                       "it drives: " + list());
  } else if (driven.size() == 1) {
    rep.loop_input = driven[0];
  } else {
    throw ParamError("loop_input",
                     "the reference \"" + ref_out + "\" drives " + std::to_string(driven.size()) +
                         " inputs (" + list() + ")",
                     "name the PID loop's reference input");
  }

  // 1. The PID loop alone.
  StepSpec spec;
  spec.final_value = rep.step_final;
  spec.initial_value = rep.step_initial;
  spec.t_step = rep.t_step;
  spec.derivative = rep.output_derivative;
  Result before_run;
  rep.before = measure_step(f, rep.output, spec, &before_run);

  // 2. Eq. (3), and the least-squares fit as a check.
  if (!(rep.before.overshoot > 0))
    throw ParamError(
        "output",
        "the step response of \"" + rep.output + "\" does not overshoot " + num(rep.step_final),
        "nothing to remove: deovershoot is for loops that overshoot");
  rep.model = identify_from_overshoot(rep.before.overshoot, rep.before.t_peak, o.dead_time);
  if (o.fit) {
    try {
      rep.fit = fit_second_order(before_run.t, before_run.column(rep.output), rep.step_final,
                                 rep.t_step, o.dead_time > 0, rep.step_initial);
    } catch (const ParamError&) {
      rep.fit.reset();  // too few samples or a response the model cannot take: report none
    }
  }

  // 3. The SMC.
  const double t_s = o.settling_ratio * rep.before.settling_2;
  if (!(t_s > 0))
    throw ParamError("output", "the PID loop's 2 % settling time is 0",
                     "the response never leaves the band after the step");
  const double lambda = std::log(50.0) / t_s;
  const double boundary = o.boundary ? *o.boundary : o.boundary_fraction * lambda * size;
  rep.design = design_smc(rep.model, t_s, o.disturbance_fraction * size, boundary);

  // 4. The new diagram: ref -> smc -> loop input.
  rep.smc_block = unique_name(dg, o.smc_name);
  Json doc = diagram_to_json(
      dg, &f.options,
      "SMC-PID (deovershoot)" + (f.description.empty() ? "" : ": " + f.description));
  doc["blocks"].push_back(
      {{"name", rep.smc_block}, {"type", "SlidingModeController"}, {"params", rep.design.params}});
  for (auto& c : doc["connections"])
    if (c[0] == ref_out && c[1] == rep.loop_input) c[0] = rep.smc_block + ".u";
  doc["connections"].push_back(Json::array({ref_out, rep.smc_block + ".y_ref"}));
  doc["connections"].push_back(Json::array({rep.output, rep.smc_block + ".y"}));
  if (!rep.output_derivative.empty())
    doc["connections"].push_back(Json::array({rep.output_derivative, rep.smc_block + ".y_dot"}));
  if (doc.contains("log")) doc["log"].push_back(rep.smc_block + ".u");
  if (!f.plugins.empty()) doc["plugins"] = f.plugins;
  Json meta = f.metadata.is_object() ? f.metadata : Json::object();
  meta["deovershoot"] = {{"reference", rep.reference},    {"loop_input", rep.loop_input},
                         {"output", rep.output},          {"model", to_json(rep.model)},
                         {"design", to_json(rep.design)}, {"before", to_json(rep.before)}};
  doc["metadata"] = meta;

  // 5. The cascade, measured the same way.
  const DiagramFile g = load_diagram_json(doc, "<deovershoot>", dir_of(f.path));
  rep.after = measure_step(g, rep.output, spec);
  doc["metadata"]["deovershoot"]["after"] = to_json(rep.after);
  if (report) *report = std::move(rep);
  return doc;
}

}  // namespace blocksim

#include "blocksim/design/second_order.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common.hpp"

namespace blocksim {
namespace {

using design_detail::num;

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

}  // namespace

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

const ParamTable<IdentifyOptions>& IdentifyOptions::table() {
  static const auto t =
      ParamTable<IdentifyOptions>()
          .number("dead_time", &IdentifyOptions::dead_time, "s",
                  "dead time, subtracted from the peak time in eq. (3)", check::nonnegative())
          .boolean("fit_delay", &IdentifyOptions::fit_delay,
                   "fit the dead time too in the least-squares fit");
  return t;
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

Json to_json(const Identification& i) {
  return {{"metrics", to_json(i.metrics)}, {"eq3", to_json(i.eq3)}, {"fit", to_json(i.fit)}};
}

Identification identify(const Diagram& diagram, const SimOptions& options,
                        const std::string& signal, const StepSpec& spec, const IdentifyOptions& o) {
  Identification out;
  Result r;
  out.metrics = measure_step(diagram, options, signal, spec, &r);
  out.eq3 = identify_from_overshoot(out.metrics.overshoot, out.metrics.t_peak, o.dead_time);
  out.fit = fit_second_order(r.t, r.column(diagram.port_name(diagram.output_ref(signal), true)),
                             spec.final_value, spec.t_step, o.fit_delay, spec.initial_value);
  return out;
}

}  // namespace blocksim

#include "blocksim/design/smc_design.hpp"

#include <algorithm>
#include <cmath>

#include "blocksim/block.hpp"
#include "common.hpp"

namespace blocksim {
namespace {

using design_detail::block_params;
using design_detail::num;

void check_model(const SecondOrderModel& m) {
  if (!(m.w_n > 0) || !std::isfinite(m.w_n))
    throw ParamError("w_n", "must be > 0, got " + num(m.w_n));
  if (!(m.zeta >= 0) || !std::isfinite(m.zeta))
    throw ParamError("zeta", "must be >= 0, got " + num(m.zeta));
}

}  // namespace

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

}  // namespace blocksim

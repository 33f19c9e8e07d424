// Sliding-mode designs for the cascade SMC-PID (equation numbers are the paper's; choices in
// docs/design-tools.md section 3):
// - the SlidingModeController design of eq. (12) from a target settling time, a bound on the
//   unknown input and a boundary layer;
// - the DelayRobustSMC design of Section 2.3 (eqs. 16-21) from intervals of w_n and zeta.
#pragma once

#include <vector>

#include "blocksim/design/second_order.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

// SlidingModeController (eq. 12) for the inner-loop model m:
//   lambda = ln(50) / t_s         on the sliding line e' = -lambda e, so |e| <= 2 % |e(0)| for
//                                 t >= t_s after reaching it
//   rho    = (1 + 0.1) V          |v| <= V: S S' = -w_n^2 (rho |S| + v S) <= -0.1 w_n^2 V |S|
//   boundary = the given layer width (0: the ideal sign)
//   tau    = min(0.1 / max(w_n, lambda), 0.3 / K),  K = w_n^2 rho / boundary (the layer's gain):
//            the filtered derivative of y (used when y_dot is not connected) ten times faster
//            than the loop, and fast enough that its lag does not destabilise S' = -K S
//            (a delay tau in that loop is harmless for K tau < 1/e)
// `params` holds {w_n, zeta, lambda, rho, boundary, tau}: SlidingModeController's parameters.
// Throws ParamError for t_s <= 0, V < 0, boundary < 0, or a model with w_n <= 0 or zeta < 0.
struct SmcDesign {
  Json params;
  double lambda = 0, rho = 0, boundary = 0, tau = 0;
  double layer_gain = 0;         // K = w_n^2 rho / boundary (inf for boundary = 0)
  double error_bound = 0;        // boundary / lambda: |e| in the layer for any |v| < rho
  double reaching_rate = 0;      // w_n^2 (rho - V): S decreases at least this fast outside
  double disturbance_bound = 0;  // V
};
Json to_json(const SmcDesign& d);
SmcDesign design_smc(const SecondOrderModel& m, double settling_time_2pct, double disturbance_bound,
                     double boundary);

// DelayRobustSMC (Section 2.3) from intervals w_n1 <= w_n <= w_n2, zeta_1 <= zeta <= zeta_2 (16):
// the nominal values are the geometric means w = sqrt(w_n1 w_n2), z = sqrt(zeta_1 zeta_2) (17)
// and beta = w_n2 / w_n1 = w^2 / w_n1^2; F (19), u_eq (20) and the state-dependent rho (21) are
// evaluated by the block. `params` holds {w_n1, w_n2, zeta_1, zeta_2, lambda, eta, boundary}.
struct Interval {
  double lo = 0, hi = 0;
};
struct DelayRobustDesign {
  Json params;
  double w_n_nominal = 0, zeta_nominal = 0;  // (17)
  double beta = 1;                           // w_n2 / w_n1
  Interval t_d;                              // dead times of the models (from the overload below)
};
Json to_json(const DelayRobustDesign& d);
// Throws ParamError for empty or non-positive intervals (0 < w_n1 <= w_n2, 0 <= zeta_1 <= zeta_2
// < 1), lambda <= 0, eta <= 0 or boundary < 0.
DelayRobustDesign design_delay_robust_smc(Interval w_n, Interval zeta, double lambda, double eta,
                                          double boundary);
// The intervals spanned by models identified at several step sizes (at least one).
DelayRobustDesign design_delay_robust_smc(const std::vector<SecondOrderModel>& models,
                                          double lambda, double eta, double boundary);

}  // namespace blocksim

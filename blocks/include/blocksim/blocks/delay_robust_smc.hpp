// DelayRobustSMC: the sliding-mode outer loop for an inner loop with input delay t_d and
// uncertain parameters (paper Section 2.3, eqs. 13-21). Derivation and choices: docs/smc.md.
//
//   y''(t) + 2 zeta w_n y'(t) + w_n^2 y(t) = w_n^2 u(t - t_d),
//   w_n1 <= w_n <= w_n2,  zeta_1 <= zeta <= zeta_2,
//
// shifted by t_d: y''(t + t_d) = f + w_n^2 u(t), f = -2 zeta w_n y'(t + t_d) - w_n^2 y(t + t_d).
// The inputs y_pred, yd_pred are y(t + t_d), y'(t + t_d) from an output predictor. With the
// nominal values as geometric means, w = sqrt(w_n1 w_n2), z = sqrt(zeta_1 zeta_2) (eq. 17), and
// the sliding function on the predicted error,
//
//   e     = y_ref(t) - y_pred,  e' = y_ref'(t) - yd_pred,  S = e' + lambda e
//   f_hat = -2 z w yd_pred - w^2 y_pred                                          (18)
//   F     = 2 (zeta_2 w_n2 - z w) |yd_pred| + (w_n2^2 - w^2) |y_pred|             (19)
//   u_eq  = (y_ref'' - f_hat + lambda e') / w^2                                  (20)
//   rho   = (F + eta) / w_n1^2 + (w^2 / w_n1^2 - 1) |u_eq|                        (21)
//   u     = u_eq + rho sat(S / boundary)
//
// F bounds |f_hat - f| over the box, and rho (recomputed at every evaluation) guarantees
// S S' <= -eta |S| outside the boundary layer for every (w_n, zeta) in the intervals
// (sign conventions as in eq. 5, e = y_ref - y; the worst case of (21) is at w_n = w_n1).
// With w_n1 = w_n2, zeta_1 = zeta_2 this is eq. (12) with rho = eta / w_n^2.
//
// Switching as in SlidingModeController: sat with zero crossings at S = +-boundary, or for
// boundary = 0 the ideal sign as a mode switched at S = 0 (the chattering guard then stops it).
//
// Partials: de = (1, -1) over (y_ref, y_pred); de' = (1, -1) over (yref_dot, yd_pred);
// dS = de' + lambda de; du_eq = (dy_ref'' - df_hat + lambda de') / w^2; drho = dF / w_n1^2 +
// (w^2 / w_n1^2 - 1) sign(u_eq) du_eq with d|a| = sign(a) da; du = du_eq + sat drho
// + rho sat' dS, sat' = 1 / boundary inside the layer, 0 outside it and for the ideal sign.
//
// | ports   | inputs: y_ref, y_pred, yd_pred, yref_dot (optional), yref_ddot (optional)     |
// |         | outputs: u, S (from y_ref, y_pred, yd_pred, yref_dot), e (y_ref, y_pred), rho |
// | params  | w_n1, w_n2 [rad/s], zeta_1, zeta_2, lambda [1/s]: required;                   |
// |         | eta = 1 [units of S'] (> 0), boundary = 0.01 (0: ideal sign)                  |
// | states  | discrete: sign mode (+-1), only when boundary = 0                             |
#pragma once

#include "blocksim/blocks/sliding_mode_controller.hpp"

namespace blocksim {

class DelayRobustSMC : public SlidingModeBase {
 public:
  static constexpr const char* kType = "DelayRobustSMC";
  static constexpr const char* kDoc =
      "Delay-robust outer-loop SMC (paper eqs. 13-21) on a predicted output y(t + t_d).";
  struct Params {
    double w_n1 = 1.0;
    double w_n2 = 1.0;
    double zeta_1 = 1.0;
    double zeta_2 = 1.0;
    double lambda = 1.0;
    double eta = 1.0;
    double boundary = 0.01;
  };
  enum Input { kYRef = 0, kYPred = 1, kYDotPred = 2, kYRefDot = 3, kYRefDDot = 4 };
  enum Output { kU = 0, kS = 1, kE = 2, kRho = 3 };

  static const ParamTable<Params>& param_table();
  explicit DelayRobustSMC(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void initialize(EventContext& ctx) const override;

  double nominal_w_n() const { return w_hat_; }
  double nominal_zeta() const { return zeta_hat_; }

 protected:
  Surface surface(const Context& ctx) const override;

 private:
  Params p_;
  double w_hat_, zeta_hat_;
};

}  // namespace blocksim

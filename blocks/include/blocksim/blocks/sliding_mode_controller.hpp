// SlidingModeController: the outer loop of the paper's cascade SMC-PID (Section 2.2, eq. 12).
// The PID-controlled inner loop is modelled by the second-order system of eqs. (2) and (7),
//
//   y'' + 2 zeta w_n y' + w_n^2 y = w_n^2 (u + v)        (v: unknown, |v| <= rho)
//
// so the output u of this block is the inner loop's reference. With e = y_ref - y (eq. 5) and
// the sliding function S = e' + lambda e, S' = w_n^2 phi_ref - (2 zeta w_n - lambda) e'
// - w_n^2 e - w_n^2 (u + v), and the control law (eqs. 9-12) is
//
//   u = phi_ref - ((2 zeta w_n - lambda) / w_n^2) e' - e + rho sat(S / boundary),
//   phi_ref = (y_ref'' + 2 zeta w_n y_ref' + w_n^2 y_ref) / w_n^2,
//
// which gives S' = -w_n^2 (rho sat(S / boundary) + v): S reaches the boundary layer
// |S| <= boundary and stays there, and e then decays like exp(-lambda t) (no overshoot).
// Derivation and choices: docs/smc.md.
//
// e' = y_ref' - y'. When the optional input y_dot is connected it is y'; otherwise y' is the
// filtered derivative of y, Y'(s) = s / (tau s + 1) Y(s), realised with one state z:
// z' = (y - z) / tau, y' = (y - z) / tau, z(t0) = y(t0) (so it starts at 0; on y, not on e, so a
// reference step gives no derivative kick). Unconnected y_ref', y_ref'' read 0 (a step reference).
//
// Switching: boundary > 0 uses sat(S / boundary); zero crossings at S = +-boundary locate its
// corners (evaluated from the present S, so a reference step that makes S jump is handled at
// once). boundary = 0 is the ideal sign(S) of eq. (12): a mode m (discrete state, +-1) switched by
// a zero crossing of g = S + m h, h = 1e-14 (|e'| + lambda |e|). The hysteresis h, some 50
// rounding units of S, only keeps g off an exact 0 right after a switch (CVODE ignores a root
// function that is exactly 0 when it restarts, and the immediate switch back would be lost).
// Sliding on S = 0 then makes the engine's chattering guard stop the run with a SolverError
// instead of switching forever.
//
// Partials: y' = y_dot (connected) or (y - z) / tau (dy' = (dy - dz) / tau); de = dy_ref - dy;
// de' = dyref_dot - dy'; dS = de' + lambda de; du = dphi_ref - ((2 zeta w_n - lambda) / w_n^2) de'
// - de + rho sat' dS (sat' = 1 / boundary inside |S| <= boundary, else 0; 0 for the ideal sign);
// dz' = (dy - dz) / tau with y_dot unconnected, 0 with it.
//
// | ports   | inputs: y_ref, y, y_dot (optional), yref_dot (optional), yref_ddot (optional) |
// |         | outputs: u (from all inputs), S (y_ref, y, y_dot, yref_dot), e (y_ref, y),    |
// |         | e_dot (y, y_dot, yref_dot)                                                    |
// | params  | w_n [rad/s], zeta, lambda [1/s]: required; rho = 0.1 [units of u];            |
// |         | boundary = 0.01 [units of S] (0: ideal sign); tau = 1e-3 s                    |
// | states  | continuous: z (derivative filter; frozen when y_dot is connected);            |
// |         | discrete: sign mode (+-1), only when boundary = 0                             |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

// The switching term shared by SlidingModeController and DelayRobustSMC: sat(S / boundary) with
// zero crossings at its corners, or for boundary = 0 the mode-based sign(S). Not registered.
class SlidingModeBase : public Block {
 public:
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const override;

 protected:
  // Declares the zero crossings and, for boundary = 0, the mode (discrete state 0).
  explicit SlidingModeBase(double boundary);
  // The sliding function S at the present inputs and states, and the magnitude of its terms
  // |e'| + lambda |e| (the scale of its rounding error).
  struct Surface {
    double s, scale;
  };
  virtual Surface surface(const Context& ctx) const = 0;
  // sat(S / boundary), or the mode (+-1) when boundary = 0.
  double switching(const Context& ctx, double s) const;
  // Sets the mode from S at the start (call from initialize()).
  void init_switching(EventContext& ctx, double s) const;
  bool ideal() const { return boundary_ == 0.0; }
  // d switching / dS: 1 / boundary inside the layer, 0 outside it and for the ideal sign.
  double switching_slope(double s) const;
  std::vector<Partial> pattern_;  // the declared entries, for support::scatter

 private:
  double boundary_;
};

class SlidingModeController : public SlidingModeBase {
 public:
  static constexpr const char* kType = "SlidingModeController";
  static constexpr const char* kDoc =
      "Outer-loop SMC of the cascade SMC-PID (paper eq. 12): u = reference of the inner loop.";
  struct Params {
    double w_n = 1.0;
    double zeta = 1.0;
    double lambda = 1.0;
    double rho = 0.1;
    double boundary = 0.01;
    double tau = 1e-3;
  };
  enum Input { kYRef = 0, kY = 1, kYDot = 2, kYRefDot = 3, kYRefDDot = 4 };
  enum Output { kU = 0, kS = 1, kE = 2, kEDot = 3 };

  static const ParamTable<Params>& param_table();
  explicit SlidingModeController(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;
  void initialize(EventContext& ctx) const override;

 protected:
  Surface surface(const Context& ctx) const override;

 private:
  struct Errors {
    double e, e_dot, s;
  };
  Errors errors(const Context& ctx) const;
  Params p_;
  double k_edot_;  // (2 zeta w_n - lambda) / w_n^2
};

}  // namespace blocksim

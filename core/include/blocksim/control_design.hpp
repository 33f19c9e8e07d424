// Control-design tools for the cascade SMC-PID of "Robust Non-Overshoot Time Responses using
// Cascade Sliding Mode-PID Control" (equation numbers are the paper's; derivations, choices and
// the readings of its garbled text in docs/design-tools.md and docs/smc.md):
//
// - step metrics of a diagram's signal, measured during the run by a StepInfo block;
// - second-order identification of a PID loop from its step response: eq. (3) from the
//   overshoot and the peak time, and a least-squares fit of (zeta, w_n, t_d) to the whole response;
// - the SlidingModeController design of eq. (12) from a target settling time, a bound on the
//   unknown input and a boundary layer;
// - the DelayRobustSMC design of Section 2.3 (eqs. 16-21) from intervals of w_n and zeta;
// - deovershoot (Remark 1): any PID loop with a Step reference gets the SMC cascaded in front of
//   it, designed from its own measured step response.
//
// The paper writes the damping ratio as delta; here, as in the blocks, it is `zeta`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "blocksim/diagram_file.hpp"
#include "blocksim/params.hpp"
#include "blocksim/result.hpp"

namespace blocksim {

// --- Step metrics -----------------------------------------------------------------------------

// What StepInfo measures (see blocks/include/blocksim/blocks/step_info.hpp for the definitions),
// read at the last sample of a run, plus whether the response ended inside each band.
struct StepMetrics {
  double overshoot = 0;   // fraction of |final - initial|
  double peak = 0;        // value of the peak
  double t_peak = 0;      // from t_step
  double rise_time = -1;  // -1: the upper level was never reached
  double settling_2 = 0;  // from t_step; t_end - t_step when not settled
  double settling_5 = 0;
  double undershoot = 0;
  double steady_error = 0;  // final - y(t_end)
  bool settled_2 = false;   // |steady_error| <= band_2 |final - initial| at the end
  bool settled_5 = false;
  double final_value = 0, initial_value = 0, t_step = 0, t_end = 0;
};
Json to_json(const StepMetrics& m);

struct StepSpec {
  double final_value = 1;  // the value the response should reach (StepInfo's `final`)
  double initial_value = 0;
  double t_step = 0;
  std::string derivative;  // a signal carrying d(signal)/dt, for exact peaks ("": none)
  double band_2 = 0.02, band_5 = 0.05, rise_low = 0.1, rise_high = 0.9;
};

// Simulates a copy of `f` with a StepInfo block on `signal` (and `spec.derivative` on its u_dot)
// and returns its outputs at the end. `signal` is also logged; the run's Result goes to `result`
// when given. Throws DiagramError for unknown signals, ParamError for bad specs and SolverError
// when the run fails.
StepMetrics measure_step(const DiagramFile& f, const std::string& signal, const StepSpec& spec,
                         Result* result = nullptr);

// --- Second-order models ----------------------------------------------------------------------

// G(s) = w_n^2 / (s^2 + 2 zeta w_n s + w_n^2) e^{-t_d s}  (eqs. 2 and 4).
struct SecondOrderModel {
  double zeta = 0;  // the paper's delta
  double w_n = 0;   // rad/s
  double t_d = 0;   // dead time, s
};
Json to_json(const SecondOrderModel& m);

// Unit step response of the underdamped model (0 <= zeta < 1), tau = t - t_d:
//   h = 1 - exp(-zeta w_n tau) (cos(w_d tau) + zeta / sqrt(1 - zeta^2) sin(w_d tau)),
//   w_d = w_n sqrt(1 - zeta^2);  h = 0 for tau <= 0.
double second_order_step(const SecondOrderModel& m, double t);

// Eq. (3), with the peak time measured after the dead time:
//   zeta = -ln(M_p) / sqrt(pi^2 + ln^2(M_p)),   w_n = pi / ((t_peak - dead_time) sqrt(1 - zeta^2)).
// These invert M_p = exp(-zeta pi / sqrt(1 - zeta^2)) and t_p = pi / w_d exactly.
// Throws ParamError for M_p outside (0, 1) or t_peak <= dead_time.
SecondOrderModel identify_from_overshoot(double overshoot_fraction, double t_peak,
                                         double dead_time = 0);

struct SecondOrderFit {
  SecondOrderModel model;  // the least-squares estimate
  SecondOrderModel start;  // the starting point (eq. 3 on the samples, see below)
  double rms = 0;          // RMS residual over the samples used, in units of y
  int samples = 0;         // samples at or after t_step
  int iterations = 0;
  bool converged = false;
};
Json to_json(const SecondOrderFit& f);

// Least-squares fit of y(t) = initial + (final - initial) h(t - t_step; zeta, w_n, t_d) to the
// samples at t >= t_step, by Levenberg-Marquardt (Marquardt's diagonal scaling, analytic
// Jacobian, Eigen): minimises sum_i r_i^2, r_i = model(t_i) - y_i, over 0 < zeta < 1, w_n > 0,
// t_d >= 0 (t_d = 0 fixed unless fit_delay). Start: eq. (3) from the largest sample and its time;
// with fit_delay, t_d and w_n from the peak time and the 10 % crossing time together (both are
// t_d plus a known multiple of 1 / w_n for the eq. (3) zeta). Converged: a relative step below
// 1e-12 (or a cost that no longer decreases at machine precision). Throws ParamError for
// mismatched or too few samples (< 4 after t_step), final == initial, or a response that does
// not overshoot (the underdamped model needs 0 < M_p < 1).
SecondOrderFit fit_second_order(const std::vector<double>& t, const std::vector<double>& y,
                                double final_value, double t_step, bool fit_delay,
                                double initial_value = 0);

// --- Sliding-mode designs ---------------------------------------------------------------------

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

// --- deovershoot (Remark 1) -------------------------------------------------------------------

struct DeovershootOptions {
  // A signal carrying the output's derivative: it feeds the SMC's y_dot and StepInfo's u_dot.
  // Empty: the SMC uses its filtered derivative, StepInfo the accepted-step peak.
  std::string output_derivative;
  // The input the reference drives that is the PID loop's reference ("pid.r"); empty: the only
  // input the reference block drives.
  std::string loop_input;
  std::string smc_name = "smc";  // made unique ("smc_2", ...) when taken
  double dead_time = 0;          // subtracted from the peak time in eq. (3)
  // Target 2 % settling time of the sliding dynamics as a fraction of the PID loop's measured
  // one: lambda = ln(50) / (settling_ratio * settling_2(PID)). Below 1 leaves room for the
  // reaching phase, so that the cascade is no slower than the PID loop alone.
  double settling_ratio = 0.8;
  // V = disturbance_fraction * |step|, rho = 1.1 V. rho of the order of the step lets the SMC's
  // output start with the same kick as the step itself (u = y + rho outside the layer).
  double disturbance_fraction = 1.0;
  // Boundary layer width in S; unset: boundary_fraction * lambda * |step|, so that the error
  // bound in the layer (boundary / lambda) is boundary_fraction of the step.
  std::optional<double> boundary;
  double boundary_fraction = 0.005;
  bool fit = true;  // also fit (zeta, w_n) by least squares on the response (for the report)
};

struct DeovershootReport {
  std::string reference, loop_input, output, output_derivative, smc_block;
  double step_initial = 0, step_final = 1, t_step = 0;
  StepMetrics before, after;  // the PID loop alone, and with the SMC
  SecondOrderModel model;     // eq. (3) from `before`
  std::optional<SecondOrderFit> fit;
  SmcDesign design;
};
Json to_json(const DeovershootReport& r);

// Simulates the loop's step response (the reference block must be a Step; its final - initial
// is the step), measures it with a StepInfo block, identifies (zeta, w_n) by eq. (3), designs
// the SlidingModeController (design_smc with the options above) and returns a new diagram (JSON,
// parameters evaluated) in which the SMC sits between the reference and the loop's reference
// input: ref -> smc.y_ref, output -> smc.y (and output_derivative -> smc.y_dot), smc.u -> the
// loop input. The new diagram is simulated and measured too; both sets of metrics go to
// `report` when given. Throws DiagramError/ParamError for bad names or options, ParamError when
// the loop does not overshoot, SolverError when a run fails.
Json deovershoot(const DiagramFile& f, const std::string& reference_block,
                 const std::string& output_signal, const DeovershootOptions& o = {},
                 DeovershootReport* report = nullptr);

}  // namespace blocksim

// Second-order identification of a PID loop from its step response, for the cascade SMC-PID of
// "Robust Non-Overshoot Time Responses using Cascade Sliding Mode-PID Control" (equation numbers
// are the paper's; derivations in docs/design-tools.md): eq. (3) from the overshoot and the peak
// time, and a least-squares fit of (zeta, w_n, t_d) to the whole response. The paper writes the
// damping ratio as delta; here, as in the blocks, it is `zeta`.
#pragma once

#include <string>
#include <vector>

#include "blocksim/design/step_metrics.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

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

// The options of `identify` (on top of stepinfo's); table() drives the CLI flags, the Python
// keyword arguments of blocksim.identify and the list in docs/design-tools.md.
struct IdentifyOptions {
  double dead_time = 0;    // subtracted from the peak time in eq. (3)
  bool fit_delay = false;  // fit the dead time too (least squares)
  static const ParamTable<IdentifyOptions>& table();
};

// identify: the step metrics of `signal` (measure_step), eq. (3) from them and the least-squares
// fit to the first run's samples (as `blocksim identify` prints them).
struct Identification {
  StepMetrics metrics;
  SecondOrderModel eq3;
  SecondOrderFit fit;
};
Json to_json(const Identification& i);  // {"metrics", "eq3", "fit"}
Identification identify(const Diagram& diagram, const SimOptions& options,
                        const std::string& signal, const StepSpec& spec,
                        const IdentifyOptions& o = {});

}  // namespace blocksim

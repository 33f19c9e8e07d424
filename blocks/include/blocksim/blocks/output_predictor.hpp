// OutputPredictor: a Smith-predictor estimate of y(t + delay) and y'(t + delay) for a loop whose
// nominal model is the paper's eq. (4), G(s) = k wn^2 / (s^2 + 2 zeta wn s + wn^2) e^{-delay s}.
//
// The block runs the delay-free model y_m'' = wn^2 (k u - y_m) - 2 zeta wn y_m' on the control
// input u and corrects the measurement with the model's own prediction of what the delay hides:
//   y_pred(t)  = y(t)  + y_m(t)  - y_m(t - delay)
//   yd_pred(t) = y'(t) + y_m'(t) - y_m'(t - delay)    (y' from input y_dot; when it is not
//                                                       connected, y' ~ y_m'(t - delay), so
//                                                       yd_pred = y_m'(t))
// With an exact model, y(t) = y_m(t - delay) and the prediction is exact. The model's history
// is a DelayLine with exact slopes (cubic Hermite), pruned to the last `delay` seconds.
//
// Partials: d(y_m')/dt: -wn^2 (y_m), -2 zeta wn (y_m'), k wn^2 (u); dy_pred/dy = 1;
// dy_pred/dy_m = 1 for delay > 0 (0 for delay = 0: the delayed model is y_m itself);
// yd_pred: d/dy_dot = 1 and d/dy_m' = 1 (delay > 0) or 0 (delay = 0) with y_dot connected,
// d/dy_m' = 1 without.
//
// | ports   | inputs: y, u, y_dot (optional); outputs: y_pred, yd_pred                |
// | params  | wn > 0 [rad/s], zeta >= 0, k = 1, delay >= 0 [s]                         |
// | states  | continuous: y_m, y_m' (the delay-free model)                            |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class OutputPredictor : public Block {
 public:
  static constexpr const char* kType = "OutputPredictor";
  static constexpr const char* kDoc =
      "Smith predictor of y(t + delay), y'(t + delay) on a second-order model.";
  struct Params {
    double wn = 1.0;
    double zeta = 0.7;
    double k = 1.0;
    double delay = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit OutputPredictor(const Params& p);

  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  // Its delayed model m(t - delay) is a history of its own states, not of an input.
  double linearization_delay() const override { return p_.delay > 0 ? -1.0 : 0.0; }
  void calc_derivatives(const Context& ctx, double* dx) const override;
  void on_step_accepted(const Context& ctx, Work& work) const override;
  std::unique_ptr<Work> make_work() const override;

 private:
  // The model's y_m and y_m' at time t - delay.
  void delayed_model(const Context& ctx, double* m) const;
  Params p_;
  std::vector<Partial> pattern_;  // the declared entries, for support::scatter
};

}  // namespace blocksim

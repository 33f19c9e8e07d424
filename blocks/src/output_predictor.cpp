#include "blocksim/blocks/output_predictor.hpp"

#include <cmath>

#include "blocksim/blocks/delay_line.hpp"
#include "support.hpp"

namespace blocksim {
namespace {

enum Input { kY = 0, kU = 1, kYDot = 2 };

struct PredictorWork : Work {
  DelayLine line{2};  // y_m, y_m' with exact slopes y_m', y_m''
  double t0 = 0.0;

  bool save(std::vector<double>& out) const override {  // [line..., t0]
    line.save(out);
    out.push_back(t0);
    return true;
  }
  bool restore(const double* data, std::size_t n) override {
    std::size_t pos = 0;
    if (!line.restore(data, n, pos) || pos + 1 != n || !std::isfinite(data[pos])) return false;
    t0 = data[pos];
    return true;
  }
};

}  // namespace

const ParamTable<OutputPredictor::Params>& OutputPredictor::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("wn", &Params::wn, "rad/s", "natural frequency of the model", check::positive())
          .number("zeta", &Params::zeta, "", "damping ratio of the model", check::nonnegative())
          .number("k", &Params::k, "", "static gain of the model")
          .number("delay", &Params::delay, "s", "input delay to predict over",
                  check::nonnegative());
  return t;
}

OutputPredictor::OutputPredictor(const Params& p) : p_(p) {
  declare_no_time_events();
  add_input("y");
  add_input("u");
  add_input("y_dot", 1, true);
  add_output("y_pred", 1, Feedthrough::inputs({kY}));
  add_output("yd_pred", 1, Feedthrough::inputs({kYDot}));
  add_states({0.0, 0.0});
  if (p.delay > 0) {
    request_step_hook(/*reads_outputs=*/false);
    limit_step(p.delay);
  }
  declare_partial(Of::output(0), Wrt::input(kY));
  declare_partial(Of::output(0), Wrt::state(0));
  declare_partial(Of::output(1), Wrt::input(kYDot));
  declare_partial(Of::output(1), Wrt::state(1));
  declare_partial(Of::derivative(0), Wrt::state(1));
  declare_partial(Of::derivative(1), Wrt::state(0));
  declare_partial(Of::derivative(1), Wrt::state(1));
  declare_partial(Of::derivative(1), Wrt::input(kU));
  provide_partials();
  pattern_ = jacobian_pattern();
}

// With delay = 0 the delayed model is the model itself (x - m = 0); otherwise m comes from the
// recorded history and does not depend on the present states.
void OutputPredictor::calc_partials(const Context& ctx, double* values) const {
  const double own = p_.delay == 0 ? 0.0 : 1.0;
  const bool ydot = ctx.connected(kYDot);
  support::LocalJacobian J = {};  // rows dx0, dx1, y_pred, yd_pred; columns x0, x1, y, u, y_dot
  J[2][2] = 1.0;
  J[2][0] = own;
  J[3][4] = ydot ? 1.0 : 0.0;
  J[3][1] = ydot ? own : 1.0;
  J[0][1] = 1.0;
  J[1][0] = -p_.wn * p_.wn;
  J[1][1] = -2 * p_.zeta * p_.wn;
  J[1][3] = p_.wn * p_.wn * p_.k;
  support::scatter(J, pattern_, 2, values);
}

std::unique_ptr<Work> OutputPredictor::make_work() const {
  return std::make_unique<PredictorWork>();
}

void OutputPredictor::delayed_model(const Context& ctx, double* m) const {
  const auto& w = ctx.work<PredictorWork>();
  const double tq = ctx.time() - p_.delay;
  if (p_.delay == 0) {
    m[0] = ctx.x()[0];
    m[1] = ctx.x()[1];
  } else if (w.line.empty() || tq <= w.t0) {
    m[0] = m[1] = 0.0;  // the model is at rest before the start
  } else {
    w.line.value(tq, true, m);
  }
}

void OutputPredictor::calc_output(const Context& ctx, int port, double* y) const {
  double m[2];
  delayed_model(ctx, m);
  const double* x = ctx.x();
  if (port == 0) {
    y[0] = ctx.in(kY) + x[0] - m[0];
  } else {
    y[0] = ctx.connected(kYDot) ? ctx.in(kYDot) + x[1] - m[1] : x[1];
  }
}

void OutputPredictor::calc_derivatives(const Context& ctx, double* dx) const {
  const double* x = ctx.x();
  dx[0] = x[1];
  dx[1] = p_.wn * p_.wn * (p_.k * ctx.in(kU)-x[0]) - 2 * p_.zeta * p_.wn * x[1];
}

void OutputPredictor::on_step_accepted(const Context& ctx, Work& work) const {
  auto& w = static_cast<PredictorWork&>(work);
  const double t = ctx.time();
  if (!w.line.empty() && t == w.line.back_time()) return;  // after an event: states are continuous
  if (w.line.empty()) w.t0 = t;
  const double* x = ctx.x();
  const double slope[2] = {x[1],
                           p_.wn * p_.wn * (p_.k * ctx.in(kU)-x[0]) - 2 * p_.zeta * p_.wn * x[1]};
  w.line.push(t, x, slope);
  w.line.prune(t - p_.delay);
}

}  // namespace blocksim

#include "blocksim/blocks/discrete_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace blocksim {

const ParamTable<DiscreteIntegrator::Params>& DiscreteIntegrator::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("method", &Params::method,
                  "integration rule: forward_euler, backward_euler or trapezoidal",
                  check::one_of({"forward_euler", "backward_euler", "trapezoidal"}))
          .number("gain", &Params::gain, "", "gain K")
          .number("sample_time", &Params::sample_time, "s", "sampling period", check::positive())
          .required()
          .number("offset", &Params::offset, "s", "time of the first hit", check::nonnegative())
          .number("x0", &Params::x0, "", "initial output y[0]")
          .number("lower", &Params::lower, "", "lower limit of the state (-inf: none)",
                  check::extended())
          .number("upper", &Params::upper, "", "upper limit of the state (inf: none)",
                  check::extended())
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

DiscreteIntegrator::DiscreteIntegrator(const Params& p)
    : lower_(p.lower), upper_(p.upper), width_(p.width) {
  declare_no_time_events();
  if (std::isnan(p.lower) || std::isnan(p.upper) || !(p.lower < p.upper))
    throw ParamError("upper",
                     "must be greater than lower = " + format_number(p.lower) + ", got " +
                         format_number(p.upper),
                     "use -inf / inf for a one-sided limit");
  if (!(p.x0 >= p.lower && p.x0 <= p.upper))
    throw ParamError("x0", "must be within [lower, upper] = [" + format_number(p.lower) + ", " +
                               format_number(p.upper) + "], got " + format_number(p.x0));
  const double kt = p.gain * p.sample_time;
  now_ = p.method == "forward_euler" ? 0.0 : p.method == "backward_euler" ? kt : 0.5 * kt;
  before_ = kt - now_;
  add_input("u", width_);
  add_output("y", width_, now_ != 0.0 ? Feedthrough::all() : Feedthrough::none());
  std::vector<double> xd(2 * width_ + 1, 0.0);  // y, u[k-1], started
  std::fill(xd.begin(), xd.begin() + width_, p.x0);
  add_discrete_states(xd);
  add_sample_time(p.sample_time, p.offset);
  provide_partials();  // the output is discrete states: no continuous dependence
}

void DiscreteIntegrator::calc_output(const Context& ctx, int, double* y) const {
  const double* xd = ctx.xd();
  std::copy(xd, xd + width_, y);
}

void DiscreteIntegrator::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* xd = ctx.xd_mut();
  double* prev = xd + width_;
  const bool started = xd[2 * width_] != 0.0;
  for (int k = 0; k < width_; ++k) {
    if (started) xd[k] = std::clamp(xd[k] + now_ * u[k] + before_ * prev[k], lower_, upper_);
    prev[k] = u[k];
  }
  xd[2 * width_] = 1.0;
}

}  // namespace blocksim

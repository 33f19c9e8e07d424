#include "blocksim/blocks/derivative.hpp"

#include <cmath>
#include <vector>

#include "support.hpp"

namespace blocksim {

const ParamTable<Derivative::Params>& Derivative::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("tau", &Params::tau, "s", "filter time constant", check::positive())
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Derivative::Derivative(const Params& p) : inv_tau_(1.0 / p.tau), width_(p.width) {
  declare_no_time_events();
  if (!(p.tau > 0) || !std::isfinite(p.tau))
    throw ParamError("tau", "must be > 0, got " + format_number(p.tau));
  check_port_width(width_);
  add_input("u", width_);
  add_output("y", width_);
  add_states(std::vector<double>(width_, 0.0));
  declare_diagonal(Of::output(0), Wrt::input(0), width_);
  declare_diagonal(Of::output(0), Wrt::state(0), width_);
  declare_diagonal(Of::derivative(0), Wrt::input(0), width_);
  declare_diagonal(Of::derivative(0), Wrt::state(0), width_);
  provide_partials();
}

void Derivative::calc_partials(const Context&, double* values) const {
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < width_; ++k) *values++ = r % 2 == 0 ? inv_tau_ : -inv_tau_;
}

void Derivative::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* x = ctx.x();
  for (int k = 0; k < width_; ++k) y[k] = (u[k] - x[k]) * inv_tau_;
}

void Derivative::calc_derivatives(const Context& ctx, double* dx) const {
  const double* u = ctx.input(0);
  const double* x = ctx.x();
  for (int k = 0; k < width_; ++k) dx[k] = (u[k] - x[k]) * inv_tau_;
}

void Derivative::initialize(EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* x = ctx.x_mut();
  for (int k = 0; k < width_; ++k) x[k] = u[k];
}

}  // namespace blocksim

#include "blocksim/blocks/integrator.hpp"

namespace blocksim {

const ParamTable<Integrator::Params>& Integrator::param_table() {
  static const auto t =
      ParamTable<Params>().vector("x0", &Params::x0, "", "initial state (its length is the width)");
  return t;
}

Integrator::Integrator(const Params& p) : width_(static_cast<int>(p.x0.size())) {
  if (width_ < 1) throw ParamError("x0", "must have at least one element");
  add_input("u", width_);
  add_output("y", width_, Feedthrough::none());
  add_states(p.x0);
}

void Integrator::calc_output(const Context& ctx, int, double* y) const {
  const double* x = ctx.x();
  for (int i = 0; i < width_; ++i) y[i] = x[i];
}

void Integrator::calc_derivatives(const Context& ctx, double* dx) const {
  const double* u = ctx.input(0);
  for (int i = 0; i < width_; ++i) dx[i] = u[i];
}

}  // namespace blocksim

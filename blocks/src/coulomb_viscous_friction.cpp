#include "blocksim/blocks/coulomb_viscous_friction.hpp"

namespace blocksim {

const ParamTable<CoulombViscousFriction::Params>& CoulombViscousFriction::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("coulomb", &Params::coulomb, "", "Coulomb friction level (offset at u = 0+)",
                  check::nonnegative())
          .number("viscous", &Params::viscous, "", "viscous friction coefficient (slope)",
                  check::nonnegative())
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

// As Sign: both switching points at 0, u = 0 the mode 0 of its own.
CoulombViscousFriction::CoulombViscousFriction(const Params& p)
    : PiecewiseBlock(p.width, {0.0, 0.0, "negative", "positive", Ties::Middle}),
      coulomb_(p.coulomb),
      viscous_(p.viscous) {
  declare_diagonal(Of::output(0), Wrt::input(0), width_);
  provide_partials();
}

void CoulombViscousFriction::calc_partials(const Context&, double* values) const {
  for (int k = 0; k < width_; ++k) values[k] = viscous_;
}

void CoulombViscousFriction::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = coulomb_ * m[k] + viscous_ * u[k];
}

}  // namespace blocksim

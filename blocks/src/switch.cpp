#include "blocksim/blocks/switch.hpp"

namespace blocksim {

const ParamTable<Switch::Params>& Switch::param_table() {
  static const auto t =
      ParamTable<Params>()
          .choice("criterion", &Params::criterion, "when y = u1 (otherwise y = u3)",
                  {{"u2>=threshold", Criterion::AtLeast},
                   {"u2>threshold", Criterion::Above},
                   {"u2~=0", Criterion::NonZero}})
          .number("threshold", &Params::threshold, "", "threshold on u2 (unused for u2~=0)")
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

// d = u2 - threshold ("above": u2 went above it); d = u2 for "u2~=0".
Switch::Switch(const Params& p)
    : SignModeBlock(p.width, {1, -1, p.criterion == Criterion::NonZero ? 0.0 : p.threshold},
                    "above", "below"),
      criterion_(p.criterion) {
  add_input("u1", width_);
  add_input("u2", width_);
  add_input("u3", width_);
  add_output("y", width_);
  declare_diagonal(Of::output(0), Wrt::input(0), width_);  // values [0, w)
  declare_diagonal(Of::output(0), Wrt::input(2), width_);  // values [w, 2w)
  provide_partials();
}

bool Switch::passes(double mode) const {
  switch (criterion_) {
    case Criterion::AtLeast:
      return mode >= 0.0;
    case Criterion::Above:
      return mode > 0.0;
    case Criterion::NonZero:
      return mode != 0.0;
  }
  return false;
}

void Switch::calc_output(const Context& ctx, int, double* y) const {
  const double* u1 = ctx.input(0);
  const double* u3 = ctx.input(2);
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = passes(m[k]) ? u1[k] : u3[k];
}

void Switch::calc_partials(const Context& ctx, double* values) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) {
    const bool pass = passes(m[k]);
    values[k] = pass ? 1.0 : 0.0;
    values[width_ + k] = pass ? 0.0 : 1.0;
  }
}

}  // namespace blocksim

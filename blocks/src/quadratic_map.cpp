#include "blocksim/blocks/quadratic_map.hpp"

namespace blocksim {

const ParamTable<QuadraticMap::Params>& QuadraticMap::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("a", &Params::a, "", "coefficient of x^2 (eq. 24: 1.374)")
          .number("b", &Params::b, "", "coefficient of x (eq. 24: -5.138)")
          .number("c", &Params::c, "", "constant term (eq. 24: 2.778)")
          .number("lower", &Params::lower, "",
                  "lower clamp of y (-inf: none; e.g. 0 for a pressure)", check::extended());
  return t;
}

QuadraticMap::QuadraticMap(const Params& p) : ClampedPolynomial({p.a, p.b, p.c}, p.lower, "a") {}

}  // namespace blocksim

#include "blocksim/blocks/discrete_state_space.hpp"

namespace blocksim {
namespace {
LinearSystem matrices(const DiscreteStateSpace::Params& p) {
  LinearSystem s;
  s.A = p.A;
  s.B = p.B;
  s.C = p.C;
  s.D = p.D;
  if (s.A.size() == 0) {  // a sampled static gain y = D u
    s.A.resize(0, 0);
    s.B.resize(0, p.D.cols());
    s.C.resize(p.D.rows(), 0);
  }
  return s;
}
}  // namespace

const ParamTable<DiscreteStateSpace::Params>& DiscreteStateSpace::param_table() {
  static const auto t =
      ParamTable<Params>()
          .matrix("A", &Params::A, "", "state matrix (n x n)")
          .matrix("B", &Params::B, "", "input matrix (n x m)")
          .matrix("C", &Params::C, "", "output matrix (p x n)")
          .matrix("D", &Params::D, "", "feedthrough matrix (p x m)")
          .vector("x0", &Params::x0, "", "initial state x[0] (default zeros)")
          .number("sample_time", &Params::sample_time, "s", "sampling period", check::positive())
          .required()
          .number("offset", &Params::offset, "s", "time of the first hit", check::nonnegative());
  return t;
}

DiscreteStateSpace::DiscreteStateSpace(const Params& p)
    : DiscreteLinear(matrices(p), p.x0, p.sample_time, p.offset) {}

}  // namespace blocksim

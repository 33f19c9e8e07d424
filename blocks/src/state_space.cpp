#include "blocksim/blocks/state_space.hpp"

#include <algorithm>

namespace blocksim {

const ParamTable<StateSpace::Params>& StateSpace::param_table() {
  static const auto t = ParamTable<Params>()
                            .matrix("A", &Params::A, "", "state matrix (n x n)")
                            .matrix("B", &Params::B, "", "input matrix (n x m)")
                            .matrix("C", &Params::C, "", "output matrix (p x n)")
                            .matrix("D", &Params::D, "", "feedthrough matrix (p x m)")
                            .vector("x0", &Params::x0, "", "initial state (default zeros)");
  return t;
}

StateSpace::StateSpace(const Params& p) {
  declare_no_time_events();
  sys_.A = p.A;
  sys_.B = p.B;
  sys_.C = p.C;
  sys_.D = p.D;
  if (sys_.A.size() == 0) {  // a static gain y = D u
    sys_.A.resize(0, 0);
    sys_.B.resize(0, p.D.cols());
    sys_.C.resize(p.D.rows(), 0);
  }
  sys_.check_shapes();
  sys_.finish();
  std::vector<double> x0 = p.x0;
  if (x0.empty()) x0.assign(sys_.states(), 0.0);
  if (static_cast<int>(x0.size()) != sys_.states())
    throw ParamError("x0", "must have " + std::to_string(sys_.states()) + " elements (rows of A)");
  add_input("u", sys_.inputs());
  add_output("y", sys_.outputs(),
             sys_.has_feedthrough() ? Feedthrough::all() : Feedthrough::none());
  add_states(x0);
  sys_.for_each_nonzero(0, [&](Of of, Wrt wrt, double v) {
    declare_partial(of, wrt);
    partials_.push_back(v);
  });
  provide_partials();
  declare_linear();
}

void StateSpace::calc_partials(const Context&, double* values) const {
  std::copy(partials_.begin(), partials_.end(), values);
}

void StateSpace::calc_output(const Context& ctx, int, double* y) const {
  sys_.output(ctx.x(), ctx.input(0), y);
}

void StateSpace::calc_derivatives(const Context& ctx, double* dx) const {
  sys_.derivatives(ctx.x(), ctx.input(0), dx);
}

}  // namespace blocksim

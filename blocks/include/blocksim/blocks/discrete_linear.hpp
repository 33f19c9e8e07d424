// DiscreteLinear: the base of the sampled linear systems (DiscreteStateSpace,
// DiscreteTransferFunction),
//
//   x[k+1] = A x[k] + B u[k],   y[k] = C x[k] + D u[k],   x[0] = x0,
//
// with the k-th hit at t_k = offset + k sample_time and u[k] = u(t_k). The output is held
// between hits (y(t) = y[k] for t_k <= t < t_k+1, C x0 before the first hit), as a Simulink
// discrete block's. Discrete states, as UnitDelay keeps them: x[k] (the output's), x[k+1]
// (computed at hit k, taken at hit k+1) and u[k]. A hit depends only on these states and the
// input, so the engine may repeat it when the inputs change later in the instant (see
// blocksim/simulator.hpp).
//
// The output reads u at the same instant when D != 0 (direct feedthrough: a loop through the
// block alone is an algebraic loop, as in Simulink), otherwise not. Partials: none (the output
// is discrete states, constant between hits): an empty pattern.
#pragma once

#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/blocks/linear_system.hpp"

namespace blocksim {

class DiscreteLinear : public Block {
 public:
  void calc_output(const Context& ctx, int port, double* y) const override;
  void on_sample_hit(int sample, EventContext& ctx) const override;
  const LinearSystem& realization() const { return sys_; }

 protected:
  // sys's shapes are checked; x0 (empty: zeros) must have sys.states() elements.
  DiscreteLinear(LinearSystem sys, std::vector<double> x0, double sample_time, double offset);

 private:
  LinearSystem sys_;
  int n_, m_;  // states, inputs: discrete states x[k] (n), x[k+1] (n), u[k] (m)
};

}  // namespace blocksim

// DiscreteIntegrator: a sampled integrator, element-wise, with hits t_k = offset + k T
// (T = sample_time) and u[k] = u(t_k):
//
//   y[0] = x0,  y[k] = y[k-1] + K T u[k-1]                  forward Euler,
//               y[k] = y[k-1] + K T u[k]                    backward Euler,
//               y[k] = y[k-1] + K T (u[k] + u[k-1]) / 2     trapezoidal      (k >= 1),
//
// each y[k] clamped to [lower, upper] (the state saturates, as Simulink's limited integrator).
// x0 is the output from the start to the second hit (Simulink's "initial condition setting:
// output"). The output is held between hits. Backward Euler and trapezoidal read u at the same
// instant (direct feedthrough: a loop through the block alone is an algebraic loop); forward
// Euler does not. A hit depends only on the states and the input, so the engine may repeat it
// when the inputs change later in the instant (see blocksim/simulator.hpp).
//
// Partials: none (the output is discrete states): an empty pattern.
//
// | ports   | inputs: u (width); outputs: y (width; feedthrough unless forward Euler)        |
// | params  | method = forward_euler/backward_euler/trapezoidal; gain K = 1; sample_time [s] |
// |         | (> 0, required), offset [s] = 0 (>= 0); x0 = 0; lower = -inf, upper = inf     |
// |         | (lower < upper, x0 within); width = 1                                          |
// | states  | discrete: y (width), u[k-1] (width), started (0 before the first hit, then 1)  |
#pragma once

#include <string>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class DiscreteIntegrator : public Block {
 public:
  static constexpr const char* kType = "DiscreteIntegrator";
  static constexpr const char* kDoc =
      "Discrete-time integrator (forward/backward Euler, trapezoidal) with gain and limits, "
      "sampled every sample_time.";
  struct Params {
    std::string method = "forward_euler";
    double gain = 1.0;
    double sample_time = 0.0;  // required
    double offset = 0.0;
    double x0 = 0.0;
    double lower = -kInfinity;
    double upper = kInfinity;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit DiscreteIntegrator(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void on_sample_hit(int sample, EventContext& ctx) const override;

 private:
  double now_, before_;  // weights of u[k] and u[k-1] in the step, times K T
  double lower_, upper_;
  int width_;
};

}  // namespace blocksim

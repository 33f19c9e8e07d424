// DiscreteTransferFunction: Y(z) / U(z) = num(z) / den(z), num and den in descending powers of z
// (Simulink's convention: num = {1}, den = {1, -0.5} is 1 / (z - 0.5), i.e.
// y[k] = 0.5 y[k-1] + u[k-1]), deg num <= deg den (causal), den[0] != 0.
//
// Realised as the controllable canonical form of num/den (the one TransferFunction uses; the
// matrices are the same in z), x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k], x[0] = 0,
// sampled at t_k = offset + k sample_time with the output held between hits (see
// blocksim/blocks/discrete_linear.hpp). Direct feedthrough when deg num == deg den (D != 0).
// DC gain num(1) / den(1).
//
// Partials: none (the output is discrete states): an empty pattern.
//
// | ports   | inputs: u; outputs: y (feedthrough when deg num == deg den)                  |
// | params  | num = {1}, den = {1, -0.5} (descending powers of z); sample_time [s] (> 0,    |
// |         | required), offset [s] = 0 (>= 0)                                             |
// | states  | discrete: x[k] (deg den), x[k+1] (deg den), u[k] (1)                         |
#pragma once

#include <vector>

#include "blocksim/blocks/discrete_linear.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class DiscreteTransferFunction : public DiscreteLinear {
 public:
  static constexpr const char* kType = "DiscreteTransferFunction";
  static constexpr const char* kDoc =
      "Discrete transfer function num(z)/den(z) (descending powers of z), sampled every "
      "sample_time.";
  struct Params {
    std::vector<double> num{1.0};
    std::vector<double> den{1.0, -0.5};
    double sample_time = 0.0;  // required
    double offset = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit DiscreteTransferFunction(const Params& p);
};

}  // namespace blocksim

// DiscreteStateSpace: x[k+1] = A x[k] + B u[k],  y[k] = C x[k] + D u[k],  x[0] = x0,
// sampled at t_k = offset + k sample_time, the output held between hits (see
// blocksim/blocks/discrete_linear.hpp for the hits, the held output and the states).
//
// y feeds through from u only when D has a nonzero entry. A empty: a sampled static gain D u.
// Partials: none (the output is discrete states): an empty pattern. Not declared linear():
// that describes continuous dependence on x and u, and here the output reads only discrete
// states.
//
// | ports   | inputs: u (cols(B)); outputs: y (rows(C), feedthrough when D != 0)          |
// | params  | A (n x n), B (n x m), C (p x n), D (p x m), x0 (n, default zeros);           |
// |         | sample_time [s] (> 0, required), offset [s] = 0 (>= 0)                       |
// | states  | discrete: x[k] (n), x[k+1] (n), u[k] (m)                                     |
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "blocksim/blocks/discrete_linear.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class DiscreteStateSpace : public DiscreteLinear {
 public:
  static constexpr const char* kType = "DiscreteStateSpace";
  static constexpr const char* kDoc =
      "Discrete state space: x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k], sampled every "
      "sample_time.";
  struct Params {
    Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, 0.5);
    Eigen::MatrixXd B = Eigen::MatrixXd::Ones(1, 1);
    Eigen::MatrixXd C = Eigen::MatrixXd::Ones(1, 1);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(1, 1);
    std::vector<double> x0;
    double sample_time = 0.0;  // required
    double offset = 0.0;
  };
  static const ParamTable<Params>& param_table();
  explicit DiscreteStateSpace(const Params& p);
};

}  // namespace blocksim

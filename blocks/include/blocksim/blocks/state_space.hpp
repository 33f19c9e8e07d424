// StateSpace: dx/dt = A x + B u,  y = C x + D u,  x(t0) = x0.
//
// y feeds through from u only when D has a nonzero entry.
//
// Partials: the structurally nonzero entries of A, B, C, D (only they are declared).
//
// | ports   | inputs: u (cols(B)); outputs: y (rows(C))                        |
// | params  | A (n x n), B (n x m), C (p x n), D (p x m), x0 (n, default zeros)   |
// | states  | continuous: x (n)                                                 |
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/blocks/linear_system.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class StateSpace : public Block {
 public:
  static constexpr const char* kType = "StateSpace";
  static constexpr const char* kDoc = "Linear state space: x' = A x + B u, y = C x + D u.";
  struct Params {
    Eigen::MatrixXd A = Eigen::MatrixXd::Constant(1, 1, -1.0);
    Eigen::MatrixXd B = Eigen::MatrixXd::Ones(1, 1);
    Eigen::MatrixXd C = Eigen::MatrixXd::Ones(1, 1);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(1, 1);
    std::vector<double> x0;
  };
  static const ParamTable<Params>& param_table();
  explicit StateSpace(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;

 private:
  LinearSystem sys_;
  std::vector<double> partials_;  // the values of the declared entries (constant)
};

}  // namespace blocksim

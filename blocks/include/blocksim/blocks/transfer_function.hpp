// TransferFunction: Y(s)/U(s) = (b_0 s^m + ... + b_m) / (a_0 s^n + ... + a_n), m <= n.
//
// Realised as the controllable canonical form, then balanced by a diagonal similarity
// transform (LinearSystem::balance) so that badly scaled coefficients do not defeat the
// solver's absolute tolerance. y feeds through from u only when m = n, so strictly proper
// transfer functions break algebraic loops.
//
// Optional output dy = dy/dt, exact where the relative degree n - m >= 1:
//   dy = C (A x + B u)   (feeds through from u only when n - m = 1).
//
// Partials: the nonzero entries of the balanced realisation's A, B, C, D; for dy those of
// C A and C B.
//
// | ports   | inputs: u; outputs: y, dy (when output_derivative)                 |
// | params  | num = [1], den = [1, 1] (descending powers), output_derivative=false |
// | states  | continuous: n (the degree of den), zero initial state              |
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/blocks/linear_system.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class TransferFunction : public Block {
 public:
  static constexpr const char* kType = "TransferFunction";
  static constexpr const char* kDoc = "SISO transfer function num(s)/den(s), proper.";
  struct Params {
    std::vector<double> num{1.0};
    std::vector<double> den{1.0, 1.0};
    bool output_derivative = false;
  };
  static const ParamTable<Params>& param_table();
  explicit TransferFunction(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;

  const LinearSystem& realization() const { return sys_; }

 private:
  LinearSystem sys_;
  std::vector<double> partials_;  // the values of the declared entries (constant)
  Eigen::RowVectorXd ca_;         // C A, for dy
  double cb_ = 0.0;               // C B
};

// Highest order of a transfer function (continuous or discrete): its realisation is a dense
// n x n matrix, and balancing it costs O(n^2) per sweep.
inline constexpr std::size_t kMaxTransferFunctionOrder = 1000;

// Controllable canonical realisation of num/den (normalised by den[0]); throws ParamError. The
// same matrices realise a transfer function in z (x[k+1] = A x[k] + B u[k]): `discrete` only
// words the messages for z.
LinearSystem realize_transfer_function(std::vector<double> num, const std::vector<double>& den,
                                       bool discrete = false);

}  // namespace blocksim

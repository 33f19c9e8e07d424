// LinearSystem: dx/dt = A x + B u, y = C x + D u, shared by StateSpace and TransferFunction.
// Evaluation writes straight into the engine's buffers (one GEMV each, no temporaries).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "blocksim/block.hpp"

namespace blocksim {

struct LinearSystem {
  Eigen::MatrixXd A, B, C, D;

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  bool has_feedthrough() const { return D.size() > 0 && D.cwiseAbs().maxCoeff() > 0.0; }

  void output(const double* x, const double* u, double* y) const;
  void derivatives(const double* x, const double* u, double* dx) const;
  // Calls f(of, wrt, value) for every nonzero entry of A (d(dx_i/dt)/dx_j), B (d(dx_i/dt)/du_j),
  // C (dy_i/dx_j) and D (dy_i/du_j), in this order, y being output `port`: the structure of the
  // block's Jacobian and, in the same order, its (constant) partials.
  template <class F>
  void for_each_nonzero(int port, F&& f) const {
    for (int i = 0; i < states(); ++i)
      for (int j = 0; j < states(); ++j)
        if (A(i, j) != 0.0) f(Of::derivative(i), Wrt::state(j), A(i, j));
    for (int i = 0; i < states(); ++i)
      for (int j = 0; j < inputs(); ++j)
        if (B(i, j) != 0.0) f(Of::derivative(i), Wrt::input(0, j), B(i, j));
    for (int i = 0; i < outputs(); ++i)
      for (int j = 0; j < states(); ++j)
        if (C(i, j) != 0.0) f(Of::output(port, i), Wrt::state(j), C(i, j));
    for (int i = 0; i < outputs(); ++i)
      for (int j = 0; j < inputs(); ++j)
        if (D(i, j) != 0.0) f(Of::output(port, i), Wrt::input(0, j), D(i, j));
  }

  // Throws ParamError naming the offending matrix when the shapes do not agree.
  void check_shapes() const;
  // Diagonal similarity transform that balances the rows and columns of [A B; C D] (Osborne's
  // iteration with powers of two, exact in floating point): x = T z. Keeps realisations of badly
  // scaled transfer functions (e.g. the DC motor's 1e-11 coefficients) well conditioned for the
  // solver's absolute tolerance. Returns the diagonal of T.
  Eigen::VectorXd balance();
};

}  // namespace blocksim

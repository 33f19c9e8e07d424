// LinearSystem: dx/dt = A x + B u, y = C x + D u, shared by StateSpace and TransferFunction.
// Evaluation writes straight into the engine's buffers (one GEMV each, no temporaries).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace blocksim {

struct LinearSystem {
  Eigen::MatrixXd A, B, C, D;

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  bool has_feedthrough() const { return D.size() > 0 && D.cwiseAbs().maxCoeff() > 0.0; }

  void output(const double* x, const double* u, double* y) const;
  void derivatives(const double* x, const double* u, double* dx) const;

  // Throws ParamError naming the offending matrix when the shapes do not agree.
  void check_shapes() const;
  // Diagonal similarity transform that balances the rows and columns of [A B; C D] (Osborne's
  // iteration with powers of two, exact in floating point): x = T z. Keeps realisations of badly
  // scaled transfer functions (e.g. the DC motor's 1e-11 coefficients) well conditioned for the
  // solver's absolute tolerance. Returns the diagonal of T.
  Eigen::VectorXd balance();
};

}  // namespace blocksim

#include "blocksim/blocks/linear_system.hpp"

#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim {

using Eigen::Map;
using Eigen::VectorXd;

// Small systems (every transfer function of ordinary order) by plain loops: Eigen's dynamic-size
// matrix-vector product costs more in dispatch than the arithmetic (a chain of 10,000 first-order
// lags spent a third of its right-hand side there).
constexpr int kSmall = 16;

void LinearSystem::output(const double* x, const double* u, double* y) const {
  const int n = states(), m = inputs(), p = outputs();
  if (n <= kSmall && m <= kSmall) {
    for (int i = 0; i < p; ++i) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += C(i, j) * x[j];
      for (int j = 0; j < m; ++j) s += D(i, j) * u[j];
      y[i] = s;
    }
    return;
  }
  Map<VectorXd> yv(y, p);
  if (n > 0)
    yv.noalias() = C * Map<const VectorXd>(x, n);
  else
    yv.setZero();
  if (m > 0) yv.noalias() += D * Map<const VectorXd>(u, m);
}

void LinearSystem::derivatives(const double* x, const double* u, double* dx) const {
  const int n = states(), m = inputs();
  if (n <= kSmall && m <= kSmall) {
    for (int i = 0; i < n; ++i) {
      double s = 0.0;
      for (int j = 0; j < n; ++j) s += A(i, j) * x[j];
      for (int j = 0; j < m; ++j) s += B(i, j) * u[j];
      dx[i] = s;
    }
    return;
  }
  Map<VectorXd> d(dx, n);
  d.noalias() = A * Map<const VectorXd>(x, n);
  if (m > 0) d.noalias() += B * Map<const VectorXd>(u, m);
}

void LinearSystem::check_shapes() const {
  auto dims = [](const Eigen::MatrixXd& m) {
    return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
  };
  const auto n = A.rows();
  if (A.cols() != n) throw ParamError("A", "must be square, got " + dims(A));
  if (B.rows() != n)
    throw ParamError("B", "must have " + std::to_string(n) + " rows (as A), got " + dims(B));
  if (C.cols() != n)
    throw ParamError("C", "must have " + std::to_string(n) + " columns (as A), got " + dims(C));
  if (D.rows() != C.rows() || D.cols() != B.cols())
    throw ParamError("D", "must be " + std::to_string(C.rows()) + "x" + std::to_string(B.cols()) +
                              " (rows of C x columns of B), got " + dims(D));
  if (C.rows() < 1 || B.cols() < 1)
    throw ParamError("D", "the system needs at least one input and one output");
}

VectorXd LinearSystem::balance() {
  const int n = states();
  VectorXd t = VectorXd::Ones(n);
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      // Off-diagonal column and row norms of state i in [A B; C D].
      const double col = A.col(i).cwiseAbs().sum() - std::fabs(A(i, i)) + C.col(i).cwiseAbs().sum();
      const double row = A.row(i).cwiseAbs().sum() - std::fabs(A(i, i)) + B.row(i).cwiseAbs().sum();
      if (col == 0.0 || row == 0.0) continue;
      const double f = std::exp2(std::round(std::log2(std::sqrt(row / col))));
      if (f == 1.0) continue;
      // x_i = f z_i: column i scales by f, row i by 1/f.
      A.col(i) *= f;
      C.col(i) *= f;
      A.row(i) /= f;
      B.row(i) /= f;
      t(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return t;
}

}  // namespace blocksim

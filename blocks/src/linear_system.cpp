#include "blocksim/blocks/linear_system.hpp"

#include <cmath>

#include "blocksim/errors.hpp"

namespace blocksim {

using Eigen::Map;
using Eigen::VectorXd;

void LinearSystem::finish() {
  packed.clear();
  const int n = states(), m = inputs(), p = outputs();
  first_output = 0;
  for (int i = 0; i < n + p; ++i) {
    if (i == n) first_output = static_cast<int>(packed.size());
    for (int j = 0; j < n + m; ++j) {
      const double v =
          i < n ? (j < n ? A(i, j) : B(i, j - n)) : (j < n ? C(i - n, j) : D(i - n, j - n));
      if (v != 0.0) packed.push_back({i < n ? i : i - n, j, v});
    }
  }
  n_states = n;
  n_outputs = p;
  n_entries = static_cast<int>(packed.size());
  use_inline = n_entries <= kInline;
  if (use_inline) std::copy(packed.begin(), packed.end(), inline_entries);
  finished = true;
}

namespace {
// out[row] = sum of value * z[col] over [first, last), z = (x, u); rows without entries are 0.
void apply(const LinearSystem::Entry* first, const LinearSystem::Entry* last, int rows, int n,
           const double* x, const double* u, double* out) {
  for (int i = 0; i < rows; ++i) out[i] = 0.0;
  for (const auto* e = first; e != last; ++e)
    out[e->row] += e->value * (e->col < n ? x[e->col] : u[e->col - n]);
}
}  // namespace

void LinearSystem::output(const double* x, const double* u, double* y) const {
  if (finished) {
    const Entry* e = entries();
    apply(e + first_output, e + n_entries, n_outputs, n_states, x, u, y);
    return;
  }
  const int n = states();
  Map<VectorXd> yv(y, outputs());
  if (n > 0)
    yv.noalias() = C * Map<const VectorXd>(x, n);
  else
    yv.setZero();
  yv.noalias() += D * Map<const VectorXd>(u, inputs());
}

void LinearSystem::derivatives(const double* x, const double* u, double* dx) const {
  if (finished) {
    const Entry* e = entries();
    apply(e, e + first_output, n_states, n_states, x, u, dx);
    return;
  }
  const int n = states();
  Map<VectorXd> d(dx, n);
  d.noalias() = A * Map<const VectorXd>(x, n);
  d.noalias() += B * Map<const VectorXd>(u, inputs());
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

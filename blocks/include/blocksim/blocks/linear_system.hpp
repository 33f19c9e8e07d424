// LinearSystem: dx/dt = A x + B u, y = C x + D u, shared by StateSpace and TransferFunction.
// Evaluation writes straight into the engine's buffers, from the nonzero entries of
// [A B; C D] packed in one array by finish() (a companion-form transfer function of order n has
// about 2n of its (n+1)^2 entries; one array instead of four Eigen allocations per block keeps a
// chain of 10,000 lags in cache).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "blocksim/block.hpp"

namespace blocksim {

struct LinearSystem {
  // One nonzero of [A B; C D]: row (a derivative, then an output), column (a state, then an
  // input), value.
  struct Entry {
    int row, col;
    double value;
  };
  // What evaluation reads, first and together (one or two cache lines per block: a chain of
  // 10,000 lags is bound by these loads, not by the arithmetic). Set by finish().
  static constexpr int kInline = 6;
  bool finished = false, use_inline = false;
  int n_states = 0, n_outputs = 0, first_output = 0, n_entries = 0;  // packed[first_output..]: C, D
  Entry inline_entries[kInline] = {};  // packed, when it is that short (a lag has 3 entries)

  Eigen::MatrixXd A, B, C, D;
  std::vector<Entry> packed;  // the nonzeros, by row

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  bool has_feedthrough() const { return D.size() > 0 && D.cwiseAbs().maxCoeff() > 0.0; }

  // After the last change to A, B, C, D: packs their nonzero entries for output() and
  // derivatives() (which use the matrices themselves until then).
  void finish();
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

  const Entry* entries() const { return use_inline ? inline_entries : packed.data(); }

  // Throws ParamError naming the offending matrix when the shapes do not agree.
  void check_shapes() const;
  // Diagonal similarity transform that balances the rows and columns of [A B; C D] (Osborne's
  // iteration with powers of two, exact in floating point): x = T z. Keeps realisations of badly
  // scaled transfer functions (e.g. the DC motor's 1e-11 coefficients) well conditioned for the
  // solver's absolute tolerance. Returns the diagonal of T.
  Eigen::VectorXd balance();
};

}  // namespace blocksim

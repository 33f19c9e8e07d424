// The transfer function of a single-input single-output LinearModel at a point v of the complex
// plane, C (vI - A)^-1 B + D: v = s for a continuous model, z for a discrete one (tests of
// blocksim/linearize.hpp).
#pragma once

#include <Eigen/Dense>
#include <complex>

#include "blocksim/linearize.hpp"

inline std::complex<double> linear_response(const blocksim::LinearModel& lm,
                                            std::complex<double> v) {
  const int n = static_cast<int>(lm.states.size());
  if (n == 0) return lm.D[0];
  Eigen::MatrixXcd M = Eigen::MatrixXcd::Identity(n, n) * v;
  Eigen::VectorXcd B(n), C(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M(i, j) -= lm.A[i * n + j];
    B(i) = lm.B[i];
    C(i) = lm.C[i];
  }
  return C.cwiseProduct(M.partialPivLu().solve(B)).sum() + lm.D[0];
}

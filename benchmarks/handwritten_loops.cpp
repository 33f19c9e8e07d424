#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "handwritten.hpp"

namespace handwritten {
namespace {

constexpr double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274, ki = 200.0;

// Per loop x = [theta, omega, i, z]: e = 1 - theta, V = kp e + ki z,
// theta' = omega, J omega' = K i - b omega, L i' = V - R i - K omega, z' = e.
int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  const int loops = *static_cast<const int*>(data);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  for (int k = 0; k < loops; ++k, x += 4, dx += 4) {
    const double e = 1.0 - x[0], v = loops_kp(k, loops) * e + ki * x[3];
    dx[0] = x[1];
    dx[1] = (K * x[2] - b * x[1]) / J;
    dx[2] = (v - R * x[2] - K * x[1]) / L;
    dx[3] = e;
  }
  return 0;
}

// The 4 x 4 block of loop k, column by column: (row, value) pairs, the diagonal included.
struct Entry {
  int row, col;
  double value;
};
std::vector<Entry> block(int k, int loops) {
  const double kp = loops_kp(k, loops);
  return {{0, 0, 0.0},    {2, 0, -kp / L}, {3, 0, -1.0},   {0, 1, 1.0},    {1, 1, -b / J},
          {2, 1, -K / L}, {1, 2, K / J},   {2, 2, -R / L}, {2, 3, ki / L}, {3, 3, 0.0}};
}

int band_jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix A, void* data, N_Vector, N_Vector,
                  N_Vector) {
  const int loops = *static_cast<const int*>(data);
  for (int k = 0; k < loops; ++k)
    for (const Entry& e : block(k, loops)) {
      const int i = 4 * k + e.row, j = 4 * k + e.col;
      SM_COLUMN_ELEMENT_B(SUNBandMatrix_Column(A, j), i, j) = e.value;
    }
  return 0;
}

int sparse_jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix A, void* data, N_Vector, N_Vector,
                    N_Vector) {
  const int loops = *static_cast<const int*>(data);
  sunindextype* ptr = SUNSparseMatrix_IndexPointers(A);
  sunindextype* idx = SUNSparseMatrix_IndexValues(A);
  sunrealtype* val = SUNSparseMatrix_Data(A);
  sunindextype nz = 0;
  for (int k = 0; k < loops; ++k) {
    const auto entries = block(k, loops);
    for (int c = 0; c < 4; ++c) {
      ptr[4 * k + c] = nz;
      for (const Entry& e : entries)
        if (e.col == c) {
          idx[nz] = 4 * k + e.row;
          val[nz++] = e.value;
        }
    }
  }
  ptr[4 * loops] = nz;
  return 0;
}

}  // namespace

double loops_kp(int k, int loops) { return 12.0 + 10.0 * k / (loops - 1); }

Loops run_loops(int loops, bool sparse) {
  const int n = 4 * loops;
  SUNContext ctx;
  check(SUNContext_Create(nullptr, &ctx));
  N_Vector y = zeros(n, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, rhs, 0.0, y));
  check(CVodeSetUserData(mem, &loops));
  check(CVodeSStolerances(mem, 1e-6, 1e-9));
  SUNMatrix a =
      sparse ? SUNSparseMatrix(n, n, 10 * loops, CSC_MAT, ctx) : SUNBandMatrix(n, 3, 3, ctx);
  SUNLinearSolver ls = sparse ? SUNLinSol_KLU(y, a, ctx) : SUNLinSol_Band(y, a, ctx);
  check(CVodeSetLinearSolver(mem, ls, a));
  check(CVodeSetJacFn(mem, sparse ? sparse_jacobian : band_jacobian));
  check(CVodeSetMaxNumSteps(mem, 100000));
  Loops h;
  sunrealtype t = 0;
  h.angles.reserve(501 * static_cast<std::size_t>(loops));
  for (int k = 0; k <= 500; ++k) {
    if (k > 0) check(CVode(mem, 1e-3 * k, y, &t, CV_NORMAL));
    for (int l = 0; l < loops; ++l) h.angles.push_back(N_VGetArrayPointer(y)[4 * l]);
  }
  read_counts(mem, h);
  release(mem, ls, a, y, ctx);
  return h;
}

}  // namespace handwritten

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "handwritten.hpp"

namespace handwritten {
namespace {

// df/dx: -1 on the diagonal, 1 below it.
int jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
             N_Vector) {
  const long n = *static_cast<const long*>(data);
  for (long j = 0; j < n; ++j) {
    sunrealtype* col = SUNBandMatrix_Column(J, j);
    SM_COLUMN_ELEMENT_B(col, j, j) = -1.0;
    if (j + 1 < n) SM_COLUMN_ELEMENT_B(col, j + 1, j) = 1.0;
  }
  return 0;
}

int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  const long n = *static_cast<const long*>(data);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  dx[0] = 1.0 - x[0];
  for (long i = 1; i < n; ++i) dx[i] = x[i - 1] - x[i];
  return 0;
}

}  // namespace

Chain run_lag_chain(long n) {
  SUNContext ctx;
  check(SUNContext_Create(nullptr, &ctx));
  N_Vector y = zeros(n, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, rhs, 0.0, y));
  check(CVodeSetUserData(mem, &n));
  check(CVodeSStolerances(mem, 1e-6, 1e-9));
  SUNMatrix a = SUNBandMatrix(n, 0, 1, ctx);
  SUNLinearSolver ls = SUNLinSol_Band(y, a, ctx);
  check(CVodeSetLinearSolver(mem, ls, a));
  check(CVodeSetJacFn(mem, jacobian));
  check(CVodeSetMaxNumSteps(mem, 100000));
  Chain h;
  sunrealtype t = 0;
  for (int k = 1; k <= 100; ++k) {
    check(CVode(mem, 0.1 * k, y, &t, CV_NORMAL));
    h.last = N_VGetArrayPointer(y)[n - 1];
  }
  read_counts(mem, h);
  release(mem, ls, a, y, ctx);
  return h;
}

}  // namespace handwritten

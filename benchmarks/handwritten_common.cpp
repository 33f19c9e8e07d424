#include <cvode/cvode.h>

#include <stdexcept>
#include <string>

#include "handwritten.hpp"

namespace handwritten {

N_Vector zeros(long n, SUNContext ctx) {
  N_Vector y = N_VNew_Serial(n, ctx);
  if (!y) throw std::runtime_error("N_VNew_Serial failed");
  N_VConst(0.0, y);
  check(N_VEnableFusedOps_Serial(y, SUNTRUE));
  return y;
}

void check(int flag) {
  if (flag < 0) throw std::runtime_error("CVODE failed: flag " + std::to_string(flag));
}

void read_counts(void* mem, Counts& c) {
  long nfe = 0, nfels = 0;
  CVodeGetNumSteps(mem, &c.steps);
  CVodeGetNumRhsEvals(mem, &nfe);
  CVodeGetNumLinRhsEvals(mem, &nfels);
  CVodeGetNumJacEvals(mem, &c.jac_evals);
  CVodeGetNumNonlinSolvIters(mem, &c.nonlinear_iterations);
  CVodeGetNumErrTestFails(mem, &c.error_test_failures);
  c.rhs_evals = nfe + nfels;
}

void release(void* mem, SUNLinearSolver ls, SUNMatrix a, N_Vector y, SUNContext ctx) {
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
}

}  // namespace handwritten

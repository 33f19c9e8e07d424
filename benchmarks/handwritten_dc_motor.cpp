#include "handwritten_dc_motor.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sundials_kernels.hpp"

namespace handwritten {
namespace {

constexpr double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274;
constexpr double ki = 200.0;

// x = [theta, omega, current, integral of e];  e = 1 - theta,  V = kp e + ki z.
int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  const double kp = *static_cast<const double*>(data);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  const double e = 1.0 - x[0];
  const double v = kp * e + ki * x[3];
  dx[0] = x[1];
  dx[1] = (K * x[2] - b * x[1]) / J;
  dx[2] = (v - R * x[2] - K * x[1]) / L;
  dx[3] = e;
  return 0;
}

void check(int flag) {
  if (flag < 0) throw std::runtime_error("CVODE failed");
}

int speed(sunrealtype, N_Vector y, sunrealtype* g, void*) {
  g[0] = N_VGetArrayPointer(y)[1];
  return 0;
}

}  // namespace

Output run_dc_motor(double t_end, double dt) { return run_dc_motor(t_end, dt, 17.0, false); }

Output run_dc_motor(double t_end, double dt, double kp, bool find_peak, bool engine_kernels) {
  SUNContext ctx;
  check(SUNContext_Create(nullptr, &ctx));
  N_Vector y = N_VNew_Serial(4, ctx);
  N_VConst(0.0, y);
  if (engine_kernels) blocksim::kernels::install(y);
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, rhs, 0.0, y));
  check(CVodeSetUserData(mem, &kp));
  if (find_peak) {
    check(CVodeRootInit(mem, 1, speed));
    int falling = -1;
    check(CVodeSetRootDirection(mem, &falling));
  }
  check(CVodeSStolerances(mem, 1e-6, 1e-9));
  SUNMatrix a = SUNDenseMatrix(4, 4, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, a, ctx);
  if (engine_kernels) blocksim::kernels::install_dense(a, ls);
  check(CVodeSetLinearSolver(mem, ls, a));
  check(CVodeSetMaxNumSteps(mem, 100000));

  Output out;
  const long n = std::lround(t_end / dt);
  out.t.reserve(n + 1);
  out.angle.reserve(n + 1);
  out.t.push_back(0.0);
  out.angle.push_back(0.0);
  sunrealtype t = 0;
  for (long k = 1; k <= n; ++k) {
    int flag;
    while ((flag = CVode(mem, k * dt, y, &t, CV_NORMAL)) == CV_ROOT_RETURN)
      out.peak = std::max(out.peak, N_VGetArrayPointer(y)[0]);  // a maximum of the angle
    check(flag);
    out.t.push_back(t);
    out.angle.push_back(N_VGetArrayPointer(y)[0]);
    out.peak = std::max(out.peak, out.angle.back());
  }
  long nfe = 0, nfels = 0;
  CVodeGetNumSteps(mem, &out.steps);
  CVodeGetNumRhsEvals(mem, &nfe);
  CVodeGetNumLinRhsEvals(mem, &nfels);
  CVodeGetNumJacEvals(mem, &out.jac_evals);
  out.rhs_evals = nfe + nfels;
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return out;
}

}  // namespace handwritten

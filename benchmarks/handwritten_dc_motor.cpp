#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "handwritten.hpp"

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

int jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix a, void* data, N_Vector, N_Vector,
             N_Vector) {
  const double kp = *static_cast<const double*>(data);
  SM_ELEMENT_D(a, 0, 1) = 1.0;
  SM_ELEMENT_D(a, 1, 1) = -b / J;
  SM_ELEMENT_D(a, 1, 2) = K / J;
  SM_ELEMENT_D(a, 2, 0) = -kp / L;
  SM_ELEMENT_D(a, 2, 1) = -K / L;
  SM_ELEMENT_D(a, 2, 2) = -R / L;
  SM_ELEMENT_D(a, 2, 3) = ki / L;
  SM_ELEMENT_D(a, 3, 0) = -1.0;
  return 0;
}

int speed(sunrealtype, N_Vector y, sunrealtype* g, void*) {
  g[0] = N_VGetArrayPointer(y)[1];
  return 0;
}

}  // namespace

DcMotor run_dc_motor(double t_end, double dt, double kp, bool find_peak, bool exact_jacobian) {
  SUNContext ctx;
  check(SUNContext_Create(nullptr, &ctx));
  N_Vector y = zeros(4, ctx);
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
  check(CVodeSetLinearSolver(mem, ls, a));
  if (exact_jacobian) check(CVodeSetJacFn(mem, jacobian));
  check(CVodeSetMaxNumSteps(mem, 100000));

  DcMotor out;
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
  read_counts(mem, out);
  release(mem, ls, a, y, ctx);
  return out;
}

std::vector<double> run_dc_motor_ensemble(const std::vector<double>& kp, int threads,
                                          bool exact_jacobian) {
  std::vector<double> overshoot(kp.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < kp.size();)
      overshoot[i] = run_dc_motor(0.5, 1e-3, kp[i], true, exact_jacobian).peak - 1.0;
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  return overshoot;
}

}  // namespace handwritten

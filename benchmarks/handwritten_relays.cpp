#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "handwritten.hpp"

namespace handwritten {
namespace {

struct State {
  int n;
  double level;
  std::vector<double> v;  // the relays' outputs
  long root_evals = 0;
};

int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  const auto& p = *static_cast<State*>(data);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  for (int k = 0; k < p.n; ++k) dx[k] = (2.0 * p.v[k] - x[k]) / relay_tau(k, p.n);
  return 0;
}

// The relay's two switching functions on its input u = -x: u - on_point, u - off_point.
int roots(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
  auto& p = *static_cast<State*>(data);
  ++p.root_evals;
  const double* x = N_VGetArrayPointer(y);
  for (int k = 0; k < p.n; ++k) {
    g[2 * k] = -x[k] - p.level;
    g[2 * k + 1] = -x[k] + p.level;
  }
  return 0;
}

int jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix A, void* data, N_Vector, N_Vector,
             N_Vector) {
  const auto& p = *static_cast<State*>(data);
  for (int k = 0; k < p.n; ++k)
    SM_COLUMN_ELEMENT_B(SUNBandMatrix_Column(A, k), k, k) = -1.0 / relay_tau(k, p.n);
  return 0;
}

}  // namespace

double relay_tau(int k, int loops) { return 1.0 + static_cast<double>(k) / loops; }

Relays run_relays(int loops, double t_end, double level) {
  State p{loops, level, std::vector<double>(loops, -1.0)};
  SUNContext ctx;
  check(SUNContext_Create(nullptr, &ctx));
  N_Vector y = zeros(loops, ctx);
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, rhs, 0.0, y));
  check(CVodeSStolerances(mem, 1e-6, 1e-9));
  check(CVodeSetUserData(mem, &p));
  SUNMatrix a = SUNBandMatrix(loops, 0, 0, ctx);
  SUNLinearSolver ls = SUNLinSol_Band(y, a, ctx);
  check(CVodeSetLinearSolver(mem, ls, a));
  check(CVodeSetJacFn(mem, jacobian));
  check(CVodeSetMaxNumSteps(mem, 10000000));
  check(CVodeRootInit(mem, 2 * loops, roots));
  check(CVodeSetStopTime(mem, t_end));
  std::vector<int> found(2 * static_cast<std::size_t>(loops));
  Relays h;
  long steps_before = 0;
  for (sunrealtype t = 0; t < t_end;) {
    const int flag = CVode(mem, t_end, y, &t, CV_NORMAL);
    check(flag);
    if (flag != CV_ROOT_RETURN) continue;
    check(CVodeGetRootInfo(mem, found.data()));
    for (int k = 0; k < loops; ++k) {
      if (found[2 * k] > 0 && p.v[k] < 0) p.v[k] = 1.0, ++h.events;       // u rose to on_point
      if (found[2 * k + 1] < 0 && p.v[k] > 0) p.v[k] = -1.0, ++h.events;  // u fell to off_point
    }
    long s = 0;
    CVodeGetNumSteps(mem, &s);
    steps_before += s;
    check(CVodeReInit(mem, t, y));
  }
  long s = 0;
  CVodeGetNumSteps(mem, &s);
  h.steps = steps_before + s;
  h.root_evals = p.root_evals;
  h.x_end = N_VGetArrayPointer(y)[0];
  release(mem, ls, a, y, ctx);
  return h;
}

}  // namespace handwritten

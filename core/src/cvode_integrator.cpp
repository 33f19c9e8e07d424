#include "cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "blocksim/errors.hpp"

namespace blocksim {

struct CvodeCallbacks {
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      return self->system_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      return self->system_.roots(t, N_VGetArrayPointer(y), g);
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }
  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector,
                      N_Vector, N_Vector) {
    auto* self = static_cast<CvodeIntegrator*>(user);
    try {
      const int flag = self->system_.jacobian(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy),
                                              self->jac_values_.data());
      if (flag == 0) self->fill_matrix(J);
      return flag;
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
  }
#if SUNDIALS_VERSION_MAJOR < 7
  static void error_handler(int, const char*, const char*, char* msg, void* user) {
    static_cast<CvodeIntegrator*>(user)->last_message_ = msg ? msg : "";
  }
#endif
};

namespace {

// SUNDIALS 6 vs 7: the context constructor and the error-message hook.
SUNContext make_context() {
  SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
  const int flag = SUNContext_Create(SUN_COMM_NULL, &ctx);
#else
  const int flag = SUNContext_Create(nullptr, &ctx);
#endif
  if (flag != 0 || !ctx) throw SolverError("SUNContext_Create failed", "", 0.0);
  return ctx;
}

void install_error_handler(void* mem, CvodeIntegrator* self) {
#if SUNDIALS_VERSION_MAJOR < 7
  CVodeSetErrHandlerFn(mem, &CvodeCallbacks::error_handler, self);
#else
  (void)mem;
  (void)self;
#endif
}

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "CV_UNKNOWN";
  std::free(name);
  return s;
}

std::string hint_for(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_ACC:
      return "the requested accuracy is below machine precision; loosen rtol/atol";
    case CV_ERR_FAILURE:
      return "the error test failed repeatedly at the minimum step: the model may have an "
             "unhandled discontinuity or a singularity; check the model or tighten max_step";
    case CV_CONV_FAILURE:
      return "Newton iteration failed to converge: the system may be stiff (use method BDF) or "
             "ill-conditioned";
    case CV_LSETUP_FAIL:
    case CV_LSOLVE_FAIL:
      return "the Jacobian is singular: check for states that do not influence the model";
    case CV_TOO_CLOSE:
      return "t_end is too close to t_start";
    default:
      return "";
  }
}

}  // namespace

#define BS_Y static_cast<N_Vector>(y_)
#define BS_CTX static_cast<SUNContext>(sunctx_)

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, int n, double t0, const double* x0,
                                 const IntegratorSettings& s)
    : system_(system), n_(n), t_(t0) {
  sunctx_ = make_context();
  y_ = N_VNew_Serial(n, BS_CTX);
  if (!y_) throw SolverError("N_VNew_Serial failed", "", t0);
  // CVODE's combinations of several vectors in one pass each (before CVodeInit: its work
  // vectors are clones of y and inherit the setting); the same sums in the same order as the
  // one-operation-at-a-time fallback, so the same bits.
  check(N_VEnableFusedOps_Serial(BS_Y, SUNTRUE), "N_VEnableFusedOps_Serial");
  std::copy(x0, x0 + n, N_VGetArrayPointer(BS_Y));
  mem_ = CVodeCreate(s.bdf ? CV_BDF : CV_ADAMS, BS_CTX);
  if (!mem_) throw SolverError("CVodeCreate failed", "", t0);
  install_error_handler(mem_, this);
  check(CVodeInit(mem_, &CvodeCallbacks::rhs, t0, BS_Y), "CVodeInit");
  check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
  check(CVodeSStolerances(mem_, s.rtol, s.atol), "CVodeSStolerances");
  matrix_ = s.matrix;
  if (s.jacobian) {
    pattern_ = *s.jacobian;
    jac_values_.assign(static_cast<std::size_t>(std::max(1, pattern_.nnz())), 0.0);
  } else if (s.matrix == MatrixKind::Sparse) {
    throw SolverError("the sparse linear solver needs the model's Jacobian", "", t0);
  }
  switch (s.matrix) {
    case MatrixKind::Band:
      a_ = SUNBandMatrix(n, s.band_upper, s.band_lower, BS_CTX);
      ls_ = SUNLinSol_Band(BS_Y, static_cast<SUNMatrix>(a_), BS_CTX);
      break;
    case MatrixKind::Sparse:
      a_ = SUNSparseMatrix(n, n, std::max(1, pattern_.nnz()), CSC_MAT, BS_CTX);
      ls_ = a_ ? SUNLinSol_KLU(BS_Y, static_cast<SUNMatrix>(a_), BS_CTX) : nullptr;
      break;
    case MatrixKind::Dense:
      a_ = SUNDenseMatrix(n, n, BS_CTX);
      ls_ = SUNLinSol_Dense(BS_Y, static_cast<SUNMatrix>(a_), BS_CTX);
      break;
  }
  if (!a_ || !ls_) throw SolverError("creating the linear solver failed", "", t0);
  check(CVodeSetLinearSolver(mem_, static_cast<SUNLinearSolver>(ls_), static_cast<SUNMatrix>(a_)),
        "CVodeSetLinearSolver");
  if (s.jacobian) check(CVodeSetJacFn(mem_, &CvodeCallbacks::jacobian), "CVodeSetJacFn");
  if (s.max_step > 0) check(CVodeSetMaxStep(mem_, s.max_step), "CVodeSetMaxStep");
  if (s.initial_step > 0) check(CVodeSetInitStep(mem_, s.initial_step), "CVodeSetInitStep");
  // Per call in normal mode; the run's total is counted by the simulator.
  check(CVodeSetMaxNumSteps(mem_, 500), "CVodeSetMaxNumSteps");
  dky_ = N_VMake_Serial(n, N_VGetArrayPointer(BS_Y), BS_CTX);
  if (!s.root_directions.empty()) {
    const int nr = static_cast<int>(s.root_directions.size());
    check(CVodeRootInit(mem_, nr, &CvodeCallbacks::roots), "CVodeRootInit");
    std::vector<int> dirs = s.root_directions;
    check(CVodeSetRootDirection(mem_, dirs.data()), "CVodeSetRootDirection");
    check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
  }
}

CvodeIntegrator::~CvodeIntegrator() {
  if (mem_) CVodeFree(&mem_);
  if (ls_) SUNLinSolFree(static_cast<SUNLinearSolver>(ls_));
  if (a_) SUNMatDestroy(static_cast<SUNMatrix>(a_));
  if (y_) N_VDestroy(BS_Y);
  if (dky_) N_VDestroy(static_cast<N_Vector>(dky_));
  if (sunctx_) {
    SUNContext ctx = BS_CTX;
    SUNContext_Free(&ctx);
  }
}

// The pattern's values into CVODE's matrix; entries outside the pattern are zero.
void CvodeIntegrator::fill_matrix(void* matrix) const {
  SUNMatrix J = static_cast<SUNMatrix>(matrix);
  const double* v = jac_values_.data();
  const int n = pattern_.n;
  switch (matrix_) {
    case MatrixKind::Dense:
      SUNMatZero(J);
      for (int j = 0; j < n; ++j) {
        sunrealtype* col = SUNDenseMatrix_Column(J, j);
        for (int k = pattern_.col_start[j]; k < pattern_.col_start[j + 1]; ++k)
          col[pattern_.row[k]] = v[k];
      }
      break;
    case MatrixKind::Band:
      SUNMatZero(J);
      for (int j = 0; j < n; ++j) {
        sunrealtype* col = SUNBandMatrix_Column(J, j);
        for (int k = pattern_.col_start[j]; k < pattern_.col_start[j + 1]; ++k)
          SM_COLUMN_ELEMENT_B(col, pattern_.row[k], j) = v[k];
      }
      break;
    case MatrixKind::Sparse: {  // the pattern is written every time: CVODE zeroes it first
      sunindextype* ptr = SUNSparseMatrix_IndexPointers(J);
      sunindextype* idx = SUNSparseMatrix_IndexValues(J);
      sunrealtype* data = SUNSparseMatrix_Data(J);
      for (int j = 0; j <= n; ++j) ptr[j] = pattern_.col_start[j];
      for (int k = 0; k < pattern_.nnz(); ++k) {
        idx[k] = pattern_.row[k];
        data[k] = v[k];
      }
      break;
    }
  }
}

const double* CvodeIntegrator::state() const { return N_VGetArrayPointer(BS_Y); }

CvodeIntegrator::Outcome CvodeIntegrator::advance(double tout, double t_stop, bool one_step) {
  // In normal mode CVODE steps past the output time and interpolates back. An event time that
  // moved earlier since (a block's next_time_event reads inputs) may now lie inside that last
  // step, behind CVODE's own time: the solution there is interpolated and CVODE restarts at it.
  const double tn = internal_time();
  if (t_stop < tn && t_stop > t_) {
    restart_x_.resize(static_cast<std::size_t>(n_));
    interpolate(t_stop, restart_x_.data());
    reinit(t_stop, restart_x_.data());
    return Outcome::StopTime;
  }
  check(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
  sunrealtype tret = t_;
  const int flag = CVode(mem_, tout, BS_Y, &tret, one_step ? CV_ONE_STEP : CV_NORMAL);
  if (flag == CV_TOO_MUCH_WORK && !one_step) {
    t_ = tret;
    return Outcome::Busy;
  }
  if (flag < 0) fail(flag, "CVode");
  t_ = tret;
  if (flag == CV_ROOT_RETURN) return Outcome::Root;
  if (flag == CV_TSTOP_RETURN || (!one_step && tout == t_stop)) {
    t_ = t_stop;  // exact, so that events scheduled at t_stop compare equal
    return Outcome::StopTime;
  }
  if (!one_step) t_ = tout;
  return Outcome::Reached;
}

double CvodeIntegrator::last_step() const {
  sunrealtype h = 0;
  CVodeGetLastStep(mem_, &h);
  return h;
}

double CvodeIntegrator::internal_time() const {
  sunrealtype t = t_;
  CVodeGetCurrentTime(mem_, &t);
  return t;
}

long CvodeIntegrator::steps() const {
  long n = 0;
  CVodeGetNumSteps(mem_, &n);
  return n + carried_.steps;
}

void CvodeIntegrator::interpolate(double t, double* out) const {
  N_Vector v = static_cast<N_Vector>(dky_);
  N_VSetArrayPointer(out, v);
  check(CVodeGetDky(mem_, t, 0, v), "CVodeGetDky");
}

void CvodeIntegrator::reinit(double t, const double* x) {
  carried_ += current_counters();  // which count no re-initialisations themselves
  ++carried_.reinits;
  std::copy(x, x + n_, N_VGetArrayPointer(BS_Y));
  check(CVodeReInit(mem_, t, BS_Y), "CVodeReInit");
  t_ = t;
}

void CvodeIntegrator::root_info(std::vector<int>& out) const {
  check(CVodeGetRootInfo(mem_, out.data()), "CVodeGetRootInfo");
}

SolverStats CvodeIntegrator::current_counters() const {
  long nst = 0, nfe = 0, nfels = 0, nje = 0, nge = 0, netf = 0, nni = 0, nncf = 0;
  CVodeGetNumSteps(mem_, &nst);
  CVodeGetNumRhsEvals(mem_, &nfe);
  CVodeGetNumLinRhsEvals(mem_, &nfels);
  CVodeGetNumJacEvals(mem_, &nje);
  CVodeGetNumGEvals(mem_, &nge);
  CVodeGetNumErrTestFails(mem_, &netf);
  CVodeGetNumNonlinSolvIters(mem_, &nni);
  CVodeGetNumNonlinSolvConvFails(mem_, &nncf);
  SolverStats s;
  s.steps = nst;
  s.rhs_evals = nfe + nfels;
  s.jac_evals = nje;
  s.root_evals = nge;
  s.error_test_failures = netf;
  s.nonlinear_iterations = nni;
  s.nonlinear_failures = nncf;
  return s;
}

SolverStats CvodeIntegrator::stats() const {
  SolverStats s = current_counters();
  s += carried_;
  return s;
}

void CvodeIntegrator::check(int flag, const char* call) const {
  if (flag < 0) fail(flag, call);
}

void CvodeIntegrator::fail(int flag, const char* call) const {
  if (pending_) {
    std::exception_ptr e = pending_;
    pending_ = nullptr;
    std::rethrow_exception(e);
  }
  std::ostringstream what;
  what << call << " failed with " << flag_name(flag) << " at t = " << t_;
  if (!last_message_.empty()) what << " (CVODE: " << last_message_ << ")";
  throw SolverError(what.str(), hint_for(flag), t_);
}

}  // namespace blocksim

// The only place that includes SUNDIALS. Wraps one CVODE instance: BDF or Adams, Newton with a
// dense, band or sparse (KLU) direct linear solver and the system's own Jacobian or CVODE's
// difference quotients, root finding, stop times and dense output. Exceptions never cross
// CVODE's C frames: callbacks store them and return -1; step() rethrows.
#pragma once

#include <exception>
#include <string>
#include <vector>

#include "blocksim/result.hpp"
#include "jacobian_structure.hpp"

namespace blocksim {

// The ODE as CVODE sees it. Return 0 on success, > 0 for a recoverable failure (CVODE retries
// with a smaller step), < 0 to stop.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int rhs(double t, const double* x, double* dx) = 0;
  virtual int roots(double t, const double* x, double* g) = 0;
  // df/dx at (t, x), fx = f(t, x), as values of IntegratorSettings::jacobian's entries.
  virtual int jacobian(double, const double*, const double*, double*) { return -1; }
};

enum class MatrixKind { Dense, Band, Sparse };

struct IntegratorSettings {
  bool bdf = true;
  double rtol = 1e-6;
  double atol = 1e-8;
  double max_step = 0.0;
  double initial_step = 0.0;
  std::vector<int> root_directions;  // one per root function: +1, -1 or 0
  // Newton's matrix: dense LU, band LU over these half-bandwidths, or KLU over the pattern.
  MatrixKind matrix = MatrixKind::Dense;
  int band_upper = 0, band_lower = 0;
  // The Jacobian's pattern when OdeSystem::jacobian() gives it (required for Sparse); nullptr:
  // CVODE's difference quotients (n right-hand sides per Jacobian dense, upper + lower + 1 band).
  const sim::CscPattern* jacobian = nullptr;
};

class CvodeIntegrator {
 public:
  // Reached: tout (normal mode) or the end of one internal step; Busy: the per-call step budget
  // ran out before tout (normal mode), the state is at the last internal step.
  enum class Outcome { Reached, Busy, StopTime, Root };

  CvodeIntegrator(OdeSystem& system, int n, double t0, const double* x0,
                  const IntegratorSettings& settings);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // Advances towards tout, never past t_stop: in one-step mode one internal step, otherwise up
  // to tout (interpolated by CVODE). Throws SolverError or the callback's exception.
  Outcome advance(double tout, double t_stop, bool one_step);
  double last_step() const;      // size of the last internal step
  double internal_time() const;  // end of the last successful internal step
  long steps() const;            // internal steps since construction
  double time() const { return t_; }
  const double* state() const;  // at time()
  // x(t) from the dense output of the last step; t must lie within it.
  void interpolate(double t, double* out) const;
  void reinit(double t, const double* x);
  void root_info(std::vector<int>& out) const;
  // Counters since construction (summed over re-initialisations).
  SolverStats stats() const;

 private:
  void check(int flag, const char* call) const;
  [[noreturn]] void fail(int flag, const char* call) const;
  SolverStats current_counters() const;

  OdeSystem& system_;
  int n_;
  double t_;
  void* sunctx_ = nullptr;  // SUNContext
  void* mem_ = nullptr;
  void* y_ = nullptr;              // N_Vector
  void* a_ = nullptr;              // SUNMatrix
  void* ls_ = nullptr;             // SUNLinearSolver
  void* dky_ = nullptr;            // N_Vector wrapping the caller's buffer for interpolate()
  SolverStats carried_;            // counters of previous re-initialisations
  std::vector<double> restart_x_;  // the state advance() restarts from (an event moved back)
  mutable std::exception_ptr pending_;
  std::string last_message_;
  sim::CscPattern pattern_;         // of the system's Jacobian, when it gives one
  std::vector<double> jac_values_;  // its values, in pattern order
  MatrixKind matrix_ = MatrixKind::Dense;
  void fill_matrix(void* J) const;

  friend struct CvodeCallbacks;
};

}  // namespace blocksim

// The hand-written C++ programs the benchmarks measure the engine by: each calls CVODE directly
// on the same equations with the same settings, as an expert would write it (the exact Jacobian
// where the engine has one, CVODE's fused vector operations on). They are compiled twice: into
// each benchmark, linked to the same optimised SUNDIALS as the engine (the true limit), and into
// `handwritten_debian`, linked to Debian's libsundials (what a program on the distribution's
// SUNDIALS gets; handwritten_main.cpp), which the benchmarks run as a child process.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <vector>

namespace handwritten {

// A serial vector of n zeros with CVODE's fused operations enabled (before CVodeInit: its work
// vectors are clones and inherit it), as the engine makes its own.
N_Vector zeros(long n, SUNContext ctx);
void check(int flag);  // throws std::runtime_error on a negative CVODE flag

struct Counts {
  long steps = 0, rhs_evals = 0, jac_evals = 0, root_evals = 0, events = 0;
  long nonlinear_iterations = 0, error_test_failures = 0;
};
// CVODE's counters of a run (rhs_evals with those of the difference-quotient Jacobian).
void read_counts(void* mem, Counts& c);
// Frees what a run made.
void release(void* mem, SUNLinearSolver ls, SUNMatrix a, N_Vector y, SUNContext ctx);

// The paper's DC-motor PI loop, integrator formulation: x = [theta, omega, i, integral of e],
// e = 1 - theta, V = kp e + ki z (ki = 200); BDF, Newton, dense LU, rtol 1e-6, atol 1e-9,
// t in [0, t_end], output every dt. exact_jacobian: the analytic df/dx, else CVODE's difference
// quotients. find_peak: CVODE's root finder on the speed (its falling zeros are the maxima of
// the angle), as the ensemble benchmark (B3) measures the overshoot.
struct DcMotor : Counts {
  std::vector<double> t, angle;
  double peak = 0;  // the largest angle
};
DcMotor run_dc_motor(double t_end, double dt, double kp, bool find_peak, bool exact_jacobian);
// B3: one run (with find_peak) per gain, overshoot = peak - 1, on `threads` threads.
std::vector<double> run_dc_motor_ensemble(const std::vector<double>& kp, int threads,
                                          bool exact_jacobian);

// A chain of n lags x_i' = x_{i-1} - x_i (x_0 = 1), t in [0, 10] s, 100 outputs, band LU
// (upper 0, lower 1) with the exact Jacobian.
struct Chain : Counts {
  double last = 0;  // x_n at t = 10
};
Chain run_lag_chain(long n);

// `loops` DC-motor PI loops side by side (4 states each, kp from 12 to 22), t in [0, 0.5] s,
// 501 outputs of every angle, exact Jacobian, band LU (half-bandwidths 3) or KLU.
double loops_kp(int k, int loops);
struct Loops : Counts {
  std::vector<double> angles;  // every loop's angle at every output time, time-major
};
Loops run_loops(int loops, bool sparse);

// `loops` relay loops x_k' = (2 v_k - x_k) / tau_k, tau_k = 1 + k/loops, v_k = +1 once -x_k
// rises to `level`, -1 once it falls to -level, x = 0 and v = -1 at t = 0; 2 root functions per
// loop, the mode flips and a CVodeReInit at each event, band LU (diagonal), t in [0, t_end].
double relay_tau(int k, int loops);
struct Relays : Counts {
  double x_end = 0;  // loop 0's state at t_end
};
Relays run_relays(int loops, double t_end, double level);

}  // namespace handwritten

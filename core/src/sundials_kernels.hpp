// SUNDIALS' serial-vector and dense-matrix kernels, compiled with the engine.
//
// Debian's SUNDIALS 6.4.1 is built without optimisation (-O0: every local lives on the stack),
// so the kernels CVODE calls on every step (linear sums, weighted norms, the dense LU and its
// solves) cost several times what they should; for a model of a few states they are a third of
// a run. SUNDIALS keeps them behind per-object operation tables so that an application can
// supply its own. These are the same loops in the same order (and without contracting a * b + c
// into one rounding), so every result is bitwise that of the stock kernels, only faster.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

namespace blocksim::kernels {

// Replaces the arithmetic operations of a serial N_Vector; clones (CVODE's work vectors) inherit
// them. Fused and vector-array operations are installed too, computing exactly what SUNDIALS'
// generic fallback computes from the single operations.
void install(N_Vector serial);

// Replaces the factorisation and solve of a SUNLinSol_Dense and the copy, zero, clone and
// A = cA + I of the SUNDenseMatrix it works on (clones, such as CVODE's saved Jacobian, inherit
// them).
void install_dense(SUNMatrix dense, SUNLinearSolver dense_solver);

// The same for a SUNLinSol_Band and its SUNBandMatrix.
void install_band(SUNMatrix band, SUNLinearSolver band_solver);

}  // namespace blocksim::kernels

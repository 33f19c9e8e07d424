// The loops follow SUNDIALS' own, case for case and in the same order, so that results are
// bitwise equal (tests/core/sundials_kernels_test.cpp compares every operation with the stock
// one). This file is compiled with -ffp-contract=off: a fused multiply-add would round once
// where SUNDIALS rounds twice.
#include "sundials_kernels.hpp"

#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

namespace blocksim::kernels {
namespace {

using Real = sunrealtype;
using Index = sunindextype;

Real* data(N_Vector v) { return NV_DATA_S(v); }
Index length(N_Vector v) { return NV_LENGTH_S(v); }

// y <- a x + y (SUNDIALS' special cases a = 1 and a = -1 give the same values)
void axpy(Real a, N_Vector x, N_Vector y) {
  const Index n = length(x);
  const Real* xd = data(x);
  Real* yd = data(y);
  for (Index i = 0; i < n; ++i) yd[i] += a * xd[i];
}

// z = a x + b y, with SUNDIALS' special cases: they differ in rounding (c (x + y) is not
// c x + c y), so they are kept, in SUNDIALS' order.
void linear_sum(Real a, N_Vector x, Real b, N_Vector y, N_Vector z) {
  if (b == 1 && z == y) return axpy(a, x, y);
  if (a == 1 && z == x) return axpy(b, y, x);
  const Index n = length(x);
  const Real *xd = data(x), *yd = data(y);
  Real* zd = data(z);
  if (a == 1 && b == 1) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  } else if (a == 1 && b == -1) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] - yd[i];
  } else if (a == -1 && b == 1) {
    for (Index i = 0; i < n; ++i) zd[i] = yd[i] - xd[i];
  } else if (a == 1) {
    for (Index i = 0; i < n; ++i) zd[i] = b * yd[i] + xd[i];
  } else if (b == 1) {
    for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] + yd[i];
  } else if (a == -1) {
    for (Index i = 0; i < n; ++i) zd[i] = b * yd[i] - xd[i];
  } else if (b == -1) {
    for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] - yd[i];
  } else if (a == b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void constant(Real c, N_Vector z) {
  const Index n = length(z);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = c;
}

void scale(Real c, N_Vector x, N_Vector z) {  // copy and negation are c x for c = 1, -1
  const Index n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const Index n = length(x);
  const Real *xd = data(x), *yd = data(y);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const Index n = length(x);
  const Real *xd = data(x), *yd = data(y);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const Index n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const Index n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = 1 / xd[i];
}

void add_constant(N_Vector x, Real b, N_Vector z) {
  const Index n = length(x);
  const Real* xd = data(x);
  Real* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

Real weighted_square_sum(N_Vector x, N_Vector w) {  // in order: no reassociation
  const Index n = length(x);
  const Real *xd = data(x), *wd = data(w);
  Real sum = 0;
  for (Index i = 0; i < n; ++i) {
    const Real p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

Real wrms_norm(N_Vector x, N_Vector w) {
  const Real mean = weighted_square_sum(x, w) / static_cast<Real>(length(x));
  return mean <= 0 ? 0 : std::sqrt(mean);  // SUNRsqrt
}

Real max_norm(N_Vector x) {
  const Index n = length(x);
  const Real* xd = data(x);
  Real max = 0;
  for (Index i = 0; i < n; ++i)
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  return max;
}

Real minimum(N_Vector x) {
  const Index n = length(x);
  const Real* xd = data(x);
  Real min = xd[0];
  for (Index i = 1; i < n; ++i)
    if (xd[i] < min) min = xd[i];
  return min;
}

// Fused and vector-array operations: what SUNDIALS' generic fallback computes from the single
// operations, without its dispatch through the operation table.
int linear_combination(int nvec, Real* c, N_Vector* X, N_Vector z) {
  scale(c[0], X[0], z);
  for (int i = 1; i < nvec; ++i) axpy(c[i], X[i], z);
  return 0;
}

int scale_add_multi(int nvec, Real* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) linear_sum(a[i], x, 1, Y[i], Z[i]);
  return 0;
}

int linear_sum_array(int nvec, Real a, N_Vector* X, Real b, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) linear_sum(a, X[i], b, Y[i], Z[i]);
  return 0;
}

int scale_array(int nvec, Real* c, N_Vector* X, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) scale(c[i], X[i], Z[i]);
  return 0;
}

int constant_array(int nvec, Real c, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) constant(c, Z[i]);
  return 0;
}

int wrms_norm_array(int nvec, N_Vector* X, N_Vector* W, Real* norms) {
  for (int i = 0; i < nvec; ++i) norms[i] = wrms_norm(X[i], W[i]);
  return 0;
}

int scale_add_multi_array(int nvec, int nsum, Real* a, N_Vector* X, N_Vector** Y, N_Vector** Z) {
  for (int i = 0; i < nvec; ++i)
    for (int j = 0; j < nsum; ++j) linear_sum(a[j], X[i], 1, Y[j][i], Z[j][i]);
  return 0;
}

int linear_combination_array(int nvec, int nsum, Real* c, N_Vector** X, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) {
    scale(c[0], X[0][i], Z[i]);
    for (int j = 1; j < nsum; ++j) axpy(c[j], X[j][i], Z[i]);
  }
  return 0;
}

// LU with partial pivoting by columns, PA = LU: the multipliers below the diagonal, U on and
// above it. Returns 0, or k + 1 for a zero pivot in column k (CVODE then retries with a fresh
// Jacobian or a smaller step).
Index lu_factor(Real** a, Index m, Index n, Index* pivot) {
  for (Index k = 0; k < n; ++k) {
    Real* col_k = a[k];
    Index l = k;
    for (Index i = k + 1; i < m; ++i)
      if (std::fabs(col_k[i]) > std::fabs(col_k[l])) l = i;
    pivot[k] = l;
    if (col_k[l] == 0) return k + 1;
    if (l != k)
      for (Index j = 0; j < n; ++j) std::swap(a[j][l], a[j][k]);
    const Real inverse_pivot = 1 / col_k[k];
    for (Index i = k + 1; i < m; ++i) col_k[i] *= inverse_pivot;
    for (Index j = k + 1; j < n; ++j) {
      Real* col_j = a[j];
      const Real a_kj = col_j[k];
      if (a_kj != 0)
        for (Index i = k + 1; i < m; ++i) col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

// Solves LU x = P b in place of b.
void lu_solve(Real* const* a, Index n, const Index* pivot, Real* b) {
  for (Index k = 0; k < n; ++k)
    if (pivot[k] != k) std::swap(b[k], b[pivot[k]]);
  for (Index k = 0; k + 1 < n; ++k) {
    const Real* col_k = a[k];
    const Real bk = b[k];
    for (Index i = k + 1; i < n; ++i) b[i] -= col_k[i] * bk;
  }
  for (Index k = n - 1; k > 0; --k) {
    const Real* col_k = a[k];
    b[k] /= col_k[k];
    const Real bk = b[k];
    for (Index i = 0; i < k; ++i) b[i] -= col_k[i] * bk;
  }
  b[0] /= a[0][0];
}

// Band LU with partial pivoting, as LINPACK's dgbfa: column k of `a` holds rows k - smu to
// k + ml at offsets 0 to smu + ml, the diagonal at smu; the multipliers are stored negated.
// Rows above the matrix's own upper bandwidth mu are the room the row swaps fill in.
Index band_lu_factor(Real** a, Index n, Index mu, Index ml, Index smu, Index* pivot) {
  for (Index c = 0; c < n; ++c) std::fill(a[c], a[c] + (smu - mu), Real(0));
  for (Index k = 0; k + 1 < n; ++k) {
    Real* diag_k = a[k] + smu;  // diag_k[i - k] is a(i, k)
    const Index last_row = std::min(n - 1, k + ml);
    Index l = k;
    Real max = std::fabs(*diag_k);
    for (Index i = k + 1; i <= last_row; ++i)
      if (std::fabs(diag_k[i - k]) > max) {
        l = i;
        max = std::fabs(diag_k[i - k]);
      }
    pivot[k] = l;
    if (diag_k[l - k] == 0) return k + 1;
    const bool swap = l != k;
    if (swap) std::swap(diag_k[l - k], *diag_k);
    const Real negative_inverse = -1 / *diag_k;
    for (Index i = k + 1; i <= last_row; ++i) diag_k[i - k] *= negative_inverse;
    const Index last_col = std::min(k + smu, n - 1);
    for (Index j = k + 1; j <= last_col; ++j) {
      Real* diag_j = a[j] + smu;  // diag_j[i - j] is a(i, j)
      const Real a_kj = diag_j[l - j];
      if (swap) {
        diag_j[l - j] = diag_j[k - j];
        diag_j[k - j] = a_kj;
      }
      if (a_kj != 0)
        for (Index i = k + 1; i <= last_row; ++i) diag_j[i - j] += a_kj * diag_k[i - k];
    }
  }
  pivot[n - 1] = n - 1;
  return a[n - 1][smu] == 0 ? n : 0;
}

void band_lu_solve(Real* const* a, Index n, Index smu, Index ml, const Index* pivot, Real* b) {
  for (Index k = 0; k + 1 < n; ++k) {
    const Index l = pivot[k];
    const Real b_l = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = b_l;
    }
    const Real* diag_k = a[k] + smu;
    const Index last_row = std::min(n - 1, k + ml);
    for (Index i = k + 1; i <= last_row; ++i) b[i] += b_l * diag_k[i - k];
  }
  for (Index k = n - 1; k >= 0; --k) {
    const Real* diag_k = a[k] + smu;
    b[k] /= *diag_k;
    const Real minus_bk = -b[k];
    for (Index i = std::max<Index>(0, k - smu); i < k; ++i) b[i] += minus_bk * diag_k[i - k];
  }
}

SUNLinearSolverContent_Dense dense_content(SUNLinearSolver s) {
  return static_cast<SUNLinearSolverContent_Dense>(s->content);
}

int dense_setup(SUNLinearSolver s, SUNMatrix a) {
  auto* c = dense_content(s);
  c->last_flag = lu_factor(SM_COLS_D(a), SM_ROWS_D(a), SM_COLUMNS_D(a), c->pivots);
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int dense_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, Real) {
  auto* c = dense_content(s);
  if (x != b) std::memcpy(data(x), data(b), sizeof(Real) * static_cast<std::size_t>(length(b)));
  lu_solve(SM_COLS_D(a), SM_COLUMNS_D(a), c->pivots, data(x));
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

std::size_t dense_bytes(SUNMatrix a) {
  return sizeof(Real) * static_cast<std::size_t>(SM_LDATA_D(a));
}

int dense_zero(SUNMatrix a) {
  std::memset(SM_DATA_D(a), 0, dense_bytes(a));
  return SUNMAT_SUCCESS;
}

int dense_copy(SUNMatrix from, SUNMatrix to) {  // SUNMatCopy(A, B): B = A
  if (SM_ROWS_D(from) != SM_ROWS_D(to) || SM_COLUMNS_D(from) != SM_COLUMNS_D(to))
    return SUNMatCopy_Dense(from, to);  // SUNDIALS' answer to mismatched sizes
  std::memcpy(SM_DATA_D(to), SM_DATA_D(from), dense_bytes(from));
  return SUNMAT_SUCCESS;
}

int dense_scale_add_identity(Real c, SUNMatrix a) {  // A = c A + I
  const Index rows = SM_ROWS_D(a), cols = SM_COLUMNS_D(a);
  for (Index j = 0; j < cols; ++j) {
    Real* col = SM_COLUMN_D(a, j);
    for (Index i = 0; i < rows; ++i) col[i] *= c;
    if (j < rows) col[j] += 1;
  }
  return SUNMAT_SUCCESS;
}

SUNMatrix dense_clone(SUNMatrix a) {
  SUNMatrix b = SUNMatClone_Dense(a);
  if (b) SUNMatCopyOps(a, b);
  return b;
}

SUNLinearSolverContent_Band band_content(SUNLinearSolver s) {
  return static_cast<SUNLinearSolverContent_Band>(s->content);
}

int band_setup(SUNLinearSolver s, SUNMatrix a) {
  auto* c = band_content(s);
  if (SM_SUBAND_B(a) < std::min(SM_COLUMNS_B(a) - 1, SM_UBAND_B(a) + SM_LBAND_B(a))) {
    c->last_flag = SUNLS_ILL_INPUT;  // no room for the fill of the row swaps
    return SUNLS_ILL_INPUT;
  }
  c->last_flag = band_lu_factor(SM_COLS_B(a), SM_COLUMNS_B(a), SM_UBAND_B(a), SM_LBAND_B(a),
                                SM_SUBAND_B(a), c->pivots);
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int band_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, Real) {
  auto* c = band_content(s);
  if (x != b) std::memcpy(data(x), data(b), sizeof(Real) * static_cast<std::size_t>(length(b)));
  band_lu_solve(SM_COLS_B(a), SM_COLUMNS_B(a), SM_SUBAND_B(a), SM_LBAND_B(a), c->pivots, data(x));
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

bool same_band_layout(SUNMatrix a, SUNMatrix b) {
  return SM_COLUMNS_B(a) == SM_COLUMNS_B(b) && SM_UBAND_B(a) == SM_UBAND_B(b) &&
         SM_LBAND_B(a) == SM_LBAND_B(b) && SM_SUBAND_B(a) == SM_SUBAND_B(b);
}

int band_zero(SUNMatrix a) {
  std::memset(SM_DATA_B(a), 0, sizeof(Real) * static_cast<std::size_t>(SM_LDATA_B(a)));
  return SUNMAT_SUCCESS;
}

// B = A. Equal layouts (CVODE's saved Jacobian is a clone) are one copy of the storage;
// the extra fill rows differ from SUNDIALS' (it zeroes them) but the factorisation zeroes
// them before reading. Other layouts go to SUNDIALS, which may widen B.
int band_copy(SUNMatrix from, SUNMatrix to) {
  if (!same_band_layout(from, to)) return SUNMatCopy_Band(from, to);
  std::memcpy(SM_DATA_B(to), SM_DATA_B(from),
              sizeof(Real) * static_cast<std::size_t>(SM_LDATA_B(from)));
  return SUNMAT_SUCCESS;
}

int band_scale_add_identity(Real c, SUNMatrix a) {  // A = c A + I over the stored band
  const Index n = SM_COLUMNS_B(a), mu = SM_UBAND_B(a), ml = SM_LBAND_B(a);
  for (Index j = 0; j < n; ++j) {
    Real* diag = SM_COLUMN_B(a, j);
    for (Index i = -mu; i <= ml; ++i) diag[i] *= c;
    diag[0] += 1;
  }
  return SUNMAT_SUCCESS;
}

SUNMatrix band_clone(SUNMatrix a) {
  SUNMatrix b = SUNMatClone_Band(a);
  if (b) SUNMatCopyOps(a, b);
  return b;
}

}  // namespace

void install(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = constant;
  o->nvprod = product;
  o->nvdiv = quotient;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inverse;
  o->nvaddconst = add_constant;
  o->nvmaxnorm = max_norm;
  o->nvmaxnormlocal = max_norm;
  o->nvwrmsnorm = wrms_norm;
  o->nvwsqrsumlocal = weighted_square_sum;
  o->nvmin = minimum;
  o->nvminlocal = minimum;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
  o->nvlinearsumvectorarray = linear_sum_array;
  o->nvscalevectorarray = scale_array;
  o->nvconstvectorarray = constant_array;
  o->nvwrmsnormvectorarray = wrms_norm_array;
  o->nvscaleaddmultivectorarray = scale_add_multi_array;
  o->nvlinearcombinationvectorarray = linear_combination_array;
}

void install_dense(SUNMatrix a, SUNLinearSolver ls) {
  a->ops->zero = dense_zero;
  a->ops->copy = dense_copy;
  a->ops->scaleaddi = dense_scale_add_identity;
  a->ops->clone = dense_clone;
  ls->ops->setup = dense_setup;
  ls->ops->solve = dense_solve;
}

void install_band(SUNMatrix a, SUNLinearSolver ls) {
  a->ops->zero = band_zero;
  a->ops->copy = band_copy;
  a->ops->scaleaddi = band_scale_add_identity;
  a->ops->clone = band_clone;
  ls->ops->setup = band_setup;
  ls->ops->solve = band_solve;
}

}  // namespace blocksim::kernels

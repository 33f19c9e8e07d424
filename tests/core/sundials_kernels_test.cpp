// The engine's SUNDIALS kernels (core/src/sundials_kernels.hpp) against SUNDIALS' own: every
// vector operation CVODE uses, with the coefficient values and aliasings SUNDIALS treats as
// special cases, the dense and band LU factorisations and solves, the matrix operations, and
// whole CVODE runs. Equal means bitwise equal (NaNs: both NaN).
#include "sundials_kernels.hpp"

#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

::testing::AssertionResult same_values(const double* a, const double* b, long n) {
  for (long i = 0; i < n; ++i)
    if (!same(a[i], b[i]))
      return ::testing::AssertionFailure() << "element " << i << ": " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

struct Context {
  SUNContext ctx = nullptr;
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
};

// Vectors in pairs: [0] with SUNDIALS' operations, [1] with the engine's, the same values.
class Pairs {
 public:
  Pairs(SUNContext ctx, long n, int count, unsigned seed, bool with_specials) : n_(n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> e(-30, 30);
    for (int k = 0; k < count; ++k) {
      N_Vector s = N_VNew_Serial(n, ctx), f = N_VNew_Serial(n, ctx);
      blocksim::kernels::install(f);
      for (long i = 0; i < n; ++i) {
        double v = std::ldexp(u(rng), e(rng));
        if (i % 7 == 3) v = 0.0;
        if (with_specials && i % 11 == 5)
          v = (i % 2) ? std::numeric_limits<double>::infinity()
                      : std::numeric_limits<double>::quiet_NaN();
        NV_Ith_S(s, i) = NV_Ith_S(f, i) = v;
      }
      stock_.push_back(s);
      fast_.push_back(f);
    }
  }
  ~Pairs() {
    for (N_Vector v : stock_) N_VDestroy(v);
    for (N_Vector v : fast_) N_VDestroy(v);
  }
  N_Vector stock(int k) const { return stock_[k]; }
  N_Vector fast(int k) const { return fast_[k]; }
  std::vector<N_Vector>& stock() { return stock_; }
  std::vector<N_Vector>& fast() { return fast_; }
  ::testing::AssertionResult agree() const {
    for (std::size_t k = 0; k < stock_.size(); ++k) {
      auto r = same_values(N_VGetArrayPointer(stock_[k]), N_VGetArrayPointer(fast_[k]), n_);
      if (!r) return r << " (vector " << k << ")";
    }
    return ::testing::AssertionSuccess();
  }

 private:
  long n_;
  std::vector<N_Vector> stock_, fast_;
};

const double kCoefficients[] = {1.0, -1.0, 0.0, 2.5, -2.5, 0.3, 1e-300, -7.0};
const long kLengths[] = {1, 4, 17, 1000};

// Runs op on both sides of every pair and checks that all vectors and results agree.
template <class Op>
void check_both(Pairs& p, Op op, const char* what) {
  const double r0 = op(p.stock(0), p.stock(1), p.stock(2), p.stock(3));
  const double r1 = op(p.fast(0), p.fast(1), p.fast(2), p.fast(3));
  EXPECT_TRUE(same(r0, r1)) << what << ": " << r0 << " vs " << r1;
  EXPECT_TRUE(p.agree()) << what;
}

TEST(SundialsKernels, LinearSumEveryCaseAndAliasing) {
  Context c;
  for (long n : kLengths)
    for (double a : kCoefficients)
      for (double b : kCoefficients)
        for (int alias = 0; alias < 4; ++alias) {
          Pairs p(c.ctx, n, 4, static_cast<unsigned>(n * 31 + alias), n > 4);
          check_both(
              p,
              [&](N_Vector x, N_Vector y, N_Vector z, N_Vector) {
                if (alias == 0) N_VLinearSum(a, x, b, y, z);  // z apart
                if (alias == 1) N_VLinearSum(a, x, b, y, x);  // z = x
                if (alias == 2) N_VLinearSum(a, x, b, y, y);  // z = y
                if (alias == 3) N_VLinearSum(a, x, b, x, z);  // x = y
                return 0.0;
              },
              "N_VLinearSum");
          if (::testing::Test::HasFailure()) {
            ADD_FAILURE() << "n " << n << " a " << a << " b " << b << " alias " << alias;
            return;
          }
        }
}

TEST(SundialsKernels, ElementwiseOperationsAndNorms) {
  Context c;
  for (long n : kLengths)
    for (double k : kCoefficients)
      for (bool specials : {false, true}) {
        Pairs p(c.ctx, n, 4, static_cast<unsigned>(n + 7), specials);
        using V = N_Vector;
        // clang-format off
        check_both(p, [&](V x, V, V z, V) { N_VScale(k, x, z); return 0.0; }, "N_VScale");
        check_both(p, [&](V x, V, V, V) { N_VScale(k, x, x); return 0.0; }, "N_VScale in place");
        check_both(p, [&](V, V, V z, V) { N_VConst(k, z); return 0.0; }, "N_VConst");
        check_both(p, [&](V x, V y, V z, V) { N_VProd(x, y, z); return 0.0; }, "N_VProd");
        check_both(p, [&](V x, V y, V z, V) { N_VDiv(x, y, z); return 0.0; }, "N_VDiv");
        check_both(p, [&](V x, V, V z, V) { N_VAbs(x, z); return 0.0; }, "N_VAbs");
        check_both(p, [&](V x, V, V z, V) { N_VInv(x, z); return 0.0; }, "N_VInv");
        check_both(p, [&](V x, V, V z, V) { N_VAddConst(x, k, z); return 0.0; }, "N_VAddConst");
        check_both(p, [&](V x, V y, V, V) { return N_VWrmsNorm(x, y); }, "N_VWrmsNorm");
        check_both(p, [&](V x, V y, V, V) { return N_VWSqrSumLocal(x, y); }, "N_VWSqrSumLocal");
        check_both(p, [&](V x, V, V, V) { return N_VMaxNorm(x); }, "N_VMaxNorm");
        check_both(p, [&](V x, V, V, V) { return N_VMin(x); }, "N_VMin");
        // clang-format on
      }
}

// The fused and vector-array operations against SUNDIALS' generic fallback, which is what a
// stock serial vector (fused operations disabled) runs.
TEST(SundialsKernels, FusedAndArrayOperationsEqualTheGenericFallback) {
  Context c;
  for (long n : kLengths)
    for (int nvec = 1; nvec <= 6; ++nvec) {
      std::vector<double> coef(kCoefficients, kCoefficients + nvec);
      for (int alias = 0; alias < 2; ++alias) {
        Pairs p(c.ctx, n, 2 * nvec + 2, static_cast<unsigned>(n * 13 + nvec), false);
        auto run = [&](std::vector<N_Vector>& v) {
          N_Vector* X = v.data();
          N_Vector* Y = v.data() + nvec;
          N_Vector z = alias ? X[0] : v[2 * nvec];
          N_VLinearCombination(nvec, coef.data(), X, z);
          N_VScaleAddMulti(nvec, coef.data(), v[2 * nvec + 1], Y, alias ? Y : X);
          N_VLinearSumVectorArray(nvec, coef[0], X, coef[nvec - 1], Y, alias ? Y : X);
          N_VScaleVectorArray(nvec, coef.data(), X, alias ? X : Y);
          N_VConstVectorArray(nvec, coef[nvec - 1], Y);
        };
        run(p.stock());
        run(p.fast());
        EXPECT_TRUE(p.agree()) << "n " << n << " nvec " << nvec << " alias " << alias;
        std::vector<double> n0(nvec), n1(nvec);
        N_VWrmsNormVectorArray(nvec, p.stock().data(), p.stock().data() + nvec, n0.data());
        N_VWrmsNormVectorArray(nvec, p.fast().data(), p.fast().data() + nvec, n1.data());
        EXPECT_TRUE(same_values(n0.data(), n1.data(), nvec));
      }
    }
}

// Entries of mixed magnitudes, and zeros; or small integers, whose equal magnitudes make the
// pivot choice a tie (the first of the largest is taken).
void fill_random(std::mt19937& rng, double* a, long count, bool integers = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> k(-2, 2);
  for (long i = 0; i < count; ++i)
    a[i] = integers ? k(rng) : (i % 5 == 2) ? 0.0 : std::ldexp(u(rng), int(i % 9) - 4);
}

// Column 1 of both column-major matrices zero (storage of `column_length` per column).
void zero_column_1(double* a, double* b, long column_length) {
  std::memset(a + column_length, 0, sizeof(double) * column_length);
  std::memset(b + column_length, 0, sizeof(double) * column_length);
}

TEST(SundialsKernels, DenseFactorisationAndSolve) {
  Context c;
  std::mt19937 rng(5);
  for (long n : {1L, 2L, 4L, 9L, 40L})
    for (int kind = 0; kind < 3; ++kind) {
      const bool singular = kind == 1, integers = kind == 2;
      if (singular && n < 2) continue;
      N_Vector y = N_VNew_Serial(n, c.ctx);
      SUNMatrix as = SUNDenseMatrix(n, n, c.ctx), af = SUNDenseMatrix(n, n, c.ctx);
      SUNLinearSolver ls = SUNLinSol_Dense(y, as, c.ctx), lf = SUNLinSol_Dense(y, af, c.ctx);
      blocksim::kernels::install_dense(af, lf);
      fill_random(rng, SUNDenseMatrix_Data(as), n * n, integers);
      std::memcpy(SUNDenseMatrix_Data(af), SUNDenseMatrix_Data(as), sizeof(double) * n * n);
      // The matrix operations CVODE's linear solver interface uses, then the factorisation.
      SUNMatrix cs = SUNMatClone(as), cf = SUNMatClone(af);
      EXPECT_EQ(cf->ops->scaleaddi, af->ops->scaleaddi) << "a clone keeps the engine's kernels";
      SUNMatCopy(as, cs);
      SUNMatCopy(af, cf);
      const double c0 = integers ? -1.0 : -0.37;  // integers stay integers
      SUNMatScaleAddI(c0, cs);
      SUNMatScaleAddI(c0, cf);
      EXPECT_TRUE(same_values(SUNDenseMatrix_Data(cs), SUNDenseMatrix_Data(cf), n * n));
      if (singular) zero_column_1(SUNDenseMatrix_Data(cs), SUNDenseMatrix_Data(cf), n);
      const int rs = SUNLinSolSetup(ls, cs), rf = SUNLinSolSetup(lf, cf);
      EXPECT_EQ(rs, rf) << "n " << n;
      EXPECT_EQ(SUNLinSolLastFlag(ls), SUNLinSolLastFlag(lf));
      if (!integers) {  // an integer matrix may be singular
        EXPECT_EQ(rf != 0, singular);
      }
      EXPECT_TRUE(same_values(SUNDenseMatrix_Data(cs), SUNDenseMatrix_Data(cf), n * n));
      if (rs == 0) {
        N_Vector bs = N_VNew_Serial(n, c.ctx), bf = N_VNew_Serial(n, c.ctx),
                 xs = N_VNew_Serial(n, c.ctx), xf = N_VNew_Serial(n, c.ctx);
        fill_random(rng, N_VGetArrayPointer(bs), n);
        std::memcpy(N_VGetArrayPointer(bf), N_VGetArrayPointer(bs), sizeof(double) * n);
        EXPECT_EQ(SUNLinSolSolve(ls, cs, xs, bs, 0.0), SUNLinSolSolve(lf, cf, xf, bf, 0.0));
        EXPECT_TRUE(same_values(N_VGetArrayPointer(xs), N_VGetArrayPointer(xf), n));
        SUNLinSolSolve(ls, cs, bs, bs, 0.0);  // in place
        SUNLinSolSolve(lf, cf, bf, bf, 0.0);
        EXPECT_TRUE(same_values(N_VGetArrayPointer(bs), N_VGetArrayPointer(bf), n));
        for (N_Vector v : {bs, bf, xs, xf}) N_VDestroy(v);
      }
      SUNMatZero(cf);
      for (long i = 0; i < n * n; ++i) EXPECT_EQ(SUNDenseMatrix_Data(cf)[i], 0.0);
      for (SUNMatrix m : {as, af, cs, cf}) SUNMatDestroy(m);
      SUNLinSolFree(ls);
      SUNLinSolFree(lf);
      N_VDestroy(y);
    }
}

TEST(SundialsKernels, BandFactorisationAndSolve) {
  Context c;
  std::mt19937 rng(9);
  for (long n : {1L, 2L, 5L, 30L})
    for (long mu : {0L, 1L, 3L})
      for (long ml : {0L, 1L, 2L})
        for (int kind = 0; kind < 3; ++kind) {
          const bool singular = kind == 1, integers = kind == 2;
          if (singular && n < 2) continue;
          N_Vector y = N_VNew_Serial(n, c.ctx);
          SUNMatrix as = SUNBandMatrix(n, mu, ml, c.ctx), af = SUNBandMatrix(n, mu, ml, c.ctx);
          SUNLinearSolver ls = SUNLinSol_Band(y, as, c.ctx), lf = SUNLinSol_Band(y, af, c.ctx);
          blocksim::kernels::install_band(af, lf);
          const long ld = SUNBandMatrix_LDim(as), count = ld * n;
          const long smu = SUNBandMatrix_StoredUpperBandwidth(as);  // room for the LU's fill
          fill_random(rng, SUNBandMatrix_Data(as), count, integers);
          std::memcpy(SUNBandMatrix_Data(af), SUNBandMatrix_Data(as), sizeof(double) * count);
          SUNMatrix cs = SUNMatClone(as), cf = SUNMatClone(af);
          EXPECT_EQ(cf->ops->scaleaddi, af->ops->scaleaddi);
          SUNMatCopy(as, cs);
          SUNMatCopy(af, cf);
          const double c0 = integers ? -1.0 : -0.37;
          SUNMatScaleAddI(c0, cs);
          SUNMatScaleAddI(c0, cf);
          // Entries within the band agree; the fill rows above it (upper bandwidth `upper`)
          // are scratch until the LU writes them.
          auto agree_in_band = [&](SUNMatrix s, SUNMatrix f, long upper) {
            for (long j = 0; j < n; ++j)
              for (long i = std::max(0L, j - upper); i <= std::min(n - 1, j + ml); ++i)
                if (!same(SM_ELEMENT_B(s, i, j), SM_ELEMENT_B(f, i, j)))
                  return ::testing::AssertionFailure() << "entry (" << i << ", " << j << ")";
            return ::testing::AssertionSuccess();
          };
          EXPECT_TRUE(agree_in_band(cs, cf, mu));
          if (singular) zero_column_1(SUNBandMatrix_Data(cs), SUNBandMatrix_Data(cf), ld);
          const int rs = SUNLinSolSetup(ls, cs), rf = SUNLinSolSetup(lf, cf);
          EXPECT_EQ(rs, rf) << "n " << n << " mu " << mu << " ml " << ml;
          EXPECT_EQ(SUNLinSolLastFlag(ls), SUNLinSolLastFlag(lf));
          if (singular) {
            EXPECT_NE(rf, 0) << "a zero column";
          }
          EXPECT_TRUE(agree_in_band(cs, cf, smu)) << "n " << n << " mu " << mu << " ml " << ml;
          if (rs == 0) {
            N_Vector bs = N_VNew_Serial(n, c.ctx), bf = N_VNew_Serial(n, c.ctx);
            fill_random(rng, N_VGetArrayPointer(bs), n);
            std::memcpy(N_VGetArrayPointer(bf), N_VGetArrayPointer(bs), sizeof(double) * n);
            SUNLinSolSolve(ls, cs, bs, bs, 0.0);
            SUNLinSolSolve(lf, cf, bf, bf, 0.0);
            EXPECT_TRUE(same_values(N_VGetArrayPointer(bs), N_VGetArrayPointer(bf), n))
                << "n " << n << " mu " << mu << " ml " << ml;
            N_VDestroy(bs);
            N_VDestroy(bf);
          }
          for (SUNMatrix m : {as, af, cs, cf}) SUNMatDestroy(m);
          SUNLinSolFree(ls);
          SUNLinSolFree(lf);
          N_VDestroy(y);
        }
}

// A stiff chain (band Jacobian by CVODE's difference quotients) and a stiff dense system, each
// run by CVODE with SUNDIALS' kernels and with the engine's: the same steps, the same numbers.
struct RunResult {
  std::vector<double> x;
  long steps = 0, rhs = 0, setups = 0;
};

int chain_rhs(sunrealtype t, N_Vector y, N_Vector dy, void*) {
  const long n = NV_LENGTH_S(y);
  const double* x = N_VGetArrayPointer(y);
  double* d = N_VGetArrayPointer(dy);
  d[0] = std::sin(10 * t) - 1000.0 * x[0] + 0.1 * x[n - 1] * x[n - 1];
  for (long i = 1; i < n; ++i) d[i] = (x[i - 1] - x[i]) * (1.0 + 100.0 * i) - 0.01 * x[i] * x[i];
  return 0;
}

RunResult run_cvode(long n, bool band, bool engine_kernels) {
  Context c;
  N_Vector y = N_VNew_Serial(n, c.ctx);
  N_VConst(0.1, y);
  if (engine_kernels) blocksim::kernels::install(y);
  void* mem = CVodeCreate(CV_BDF, c.ctx);
  CVodeInit(mem, chain_rhs, 0.0, y);
  CVodeSStolerances(mem, 1e-7, 1e-10);
  SUNMatrix a = band ? SUNBandMatrix(n, 1, 1, c.ctx) : SUNDenseMatrix(n, n, c.ctx);
  SUNLinearSolver ls = band ? SUNLinSol_Band(y, a, c.ctx) : SUNLinSol_Dense(y, a, c.ctx);
  if (engine_kernels) {
    if (band)
      blocksim::kernels::install_band(a, ls);
    else
      blocksim::kernels::install_dense(a, ls);
  }
  CVodeSetLinearSolver(mem, ls, a);
  CVodeSetMaxNumSteps(mem, 100000);
  RunResult r;
  sunrealtype t = 0;
  for (int k = 1; k <= 50; ++k) {
    EXPECT_GE(CVode(mem, 0.02 * k, y, &t, CV_NORMAL), 0);
    r.x.insert(r.x.end(), N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n);
  }
  CVodeGetNumSteps(mem, &r.steps);
  CVodeGetNumRhsEvals(mem, &r.rhs);
  CVodeGetNumLinSolvSetups(mem, &r.setups);
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(y);
  return r;
}

TEST(SundialsKernels, CvodeRunsAreBitwiseTheSame) {
  for (bool band : {false, true}) {
    const long n = band ? 200 : 12;
    const RunResult s = run_cvode(n, band, false), f = run_cvode(n, band, true);
    EXPECT_GT(s.steps, 50);
    EXPECT_EQ(s.steps, f.steps) << (band ? "band" : "dense");
    EXPECT_EQ(s.rhs, f.rhs);
    EXPECT_EQ(s.setups, f.setups);
    ASSERT_EQ(s.x.size(), f.x.size());
    EXPECT_TRUE(same_values(s.x.data(), f.x.data(), static_cast<long>(s.x.size())));
  }
}

}  // namespace

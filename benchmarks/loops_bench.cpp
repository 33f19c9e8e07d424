// Many loops in one model: 200 independent copies of the paper's E1 DC-motor PI loop
// (diagrams/paper/e1_pid.json: TransferFunction plant (22) + PID, Kp from 12 to 22 across the
// loops, Ki = 200), t in [0, 0.5] s, 501 outputs of every angle, rtol 1e-6, atol 1e-9, BDF; the
// Jacobian is block-diagonal. Against a hand-written C++ program that calls CVODE directly on
// the same 800 equations with the exact Jacobian, once with band LU (half-bandwidths 3) and
// once with KLU; the ratio is to the faster. Prints time, steps, RHS and Jacobian evaluations
// and peak memory of each; and the band program again with the engine's SUNDIALS kernels
// (core/src/sundials_kernels.hpp; Debian's SUNDIALS is built without optimisation), against
// which the ratio is the engine's own overhead.
//
//   bench_loops [repetitions]
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "sundials_kernels.hpp"
#include "timing.hpp"

namespace {

using bench::clock_type;
double hand_base = 0;  // resident memory before a hand-written run
using bench::median;
using bench::seconds_since;

constexpr int kLoops = 200;
constexpr double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274, ki = 200.0;

double kp(int k) { return 12.0 + 10.0 * k / (kLoops - 1); }

blocksim::Diagram loops() {
  blocksim::Diagram d;
  for (int k = 0; k < kLoops; ++k) {
    const std::string s = std::to_string(k);
    d.add("Step", "ref" + s, {{"time", 0.0}});
    d.add("PID", "pid" + s, {{"kp", kp(k)}, {"ki", ki}, {"kd", 0.0}});
    d.add("TransferFunction", "motor" + s,
          {{"num", {K}}, {"den", {J * L, J * R + b * L, b * R + K * K, 0.0}}});
    d.connect("ref" + s + ".y", "pid" + s + ".r");
    d.connect("motor" + s + ".y", "pid" + s + ".y");
    d.connect("pid" + s + ".u", "motor" + s + ".u");
  }
  return d;
}

// Per loop x = [theta, omega, i, z]: e = 1 - theta, V = kp e + ki z,
// theta' = omega, J omega' = K i - b omega, L i' = V - R i - K omega, z' = e.
int rhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  for (int k = 0; k < kLoops; ++k, x += 4, dx += 4) {
    const double e = 1.0 - x[0], v = kp(k) * e + ki * x[3];
    dx[0] = x[1];
    dx[1] = (K * x[2] - b * x[1]) / J;
    dx[2] = (v - R * x[2] - K * x[1]) / L;
    dx[3] = e;
  }
  return 0;
}

// The 4 x 4 block of loop k, column by column: (row, value) pairs, the diagonal included.
struct Entry {
  int row, col;
  double value;
};
std::vector<Entry> block(int k) {
  return {{0, 0, 0.0},    {2, 0, -kp(k) / L}, {3, 0, -1.0},   {0, 1, 1.0},    {1, 1, -b / J},
          {2, 1, -K / L}, {1, 2, K / J},      {2, 2, -R / L}, {2, 3, ki / L}, {3, 3, 0.0}};
}

int band_jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix A, void*, N_Vector, N_Vector,
                  N_Vector) {
  for (int k = 0; k < kLoops; ++k)
    for (const Entry& e : block(k)) {
      const int i = 4 * k + e.row, j = 4 * k + e.col;
      SM_COLUMN_ELEMENT_B(SUNBandMatrix_Column(A, j), i, j) = e.value;
    }
  return 0;
}

int sparse_jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix A, void*, N_Vector, N_Vector,
                    N_Vector) {
  sunindextype* ptr = SUNSparseMatrix_IndexPointers(A);
  sunindextype* idx = SUNSparseMatrix_IndexValues(A);
  sunrealtype* val = SUNSparseMatrix_Data(A);
  sunindextype nz = 0;
  for (int k = 0; k < kLoops; ++k) {
    const auto entries = block(k);
    for (int c = 0; c < 4; ++c) {
      ptr[4 * k + c] = nz;
      for (const Entry& e : entries)
        if (e.col == c) {
          idx[nz] = 4 * k + e.row;
          val[nz++] = e.value;
        }
    }
  }
  ptr[4 * kLoops] = nz;
  return 0;
}

void check(int flag) {
  if (flag < 0) throw std::runtime_error("CVODE failed");
}

struct Hand {
  std::vector<double> angles;  // every loop's angle at every output time
  long steps = 0, rhs = 0, jac = 0;
  double peak_mib = 0;
};

Hand handwritten(bool sparse, bool engine_kernels = false) {
  const int n = 4 * kLoops;
  SUNContext ctx;
  check(SUNContext_Create(nullptr, &ctx));
  N_Vector y = N_VNew_Serial(n, ctx);
  N_VConst(0.0, y);
  if (engine_kernels) blocksim::kernels::install(y);
  void* mem = CVodeCreate(CV_BDF, ctx);
  check(CVodeInit(mem, rhs, 0.0, y));
  check(CVodeSStolerances(mem, 1e-6, 1e-9));
  SUNMatrix a =
      sparse ? SUNSparseMatrix(n, n, 10 * kLoops, CSC_MAT, ctx) : SUNBandMatrix(n, 3, 3, ctx);
  SUNLinearSolver ls = sparse ? SUNLinSol_KLU(y, a, ctx) : SUNLinSol_Band(y, a, ctx);
  if (engine_kernels && !sparse) blocksim::kernels::install_band(a, ls);
  check(CVodeSetLinearSolver(mem, ls, a));
  check(CVodeSetJacFn(mem, sparse ? sparse_jacobian : band_jacobian));
  check(CVodeSetMaxNumSteps(mem, 100000));
  Hand h;
  sunrealtype t = 0;
  h.angles.reserve(501 * kLoops);
  for (int k = 0; k <= 500; ++k) {
    if (k > 0) check(CVode(mem, 1e-3 * k, y, &t, CV_NORMAL));
    for (int l = 0; l < kLoops; ++l) h.angles.push_back(N_VGetArrayPointer(y)[4 * l]);
  }
  long nfe = 0, nfels = 0;
  CVodeGetNumSteps(mem, &h.steps);
  CVodeGetNumRhsEvals(mem, &nfe);
  CVodeGetNumLinRhsEvals(mem, &nfels);
  CVodeGetNumJacEvals(mem, &h.jac);
  h.rhs = nfe + nfels;
  h.peak_mib = bench::peak_memory_mib() - hand_base;
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const auto t_compile = clock_type::now();
  const blocksim::Model m(loops());
  const double compile = seconds_since(t_compile);
  blocksim::SimOptions o;
  o.t_end = 0.5;
  o.max_step = 0;  // unlimited, as in the hand-written program
  o.output_step = 1e-3;
  o.rtol = 1e-6;
  o.atol = 1e-9;
  for (int k = 0; k < kLoops; ++k) o.log.push_back("motor" + std::to_string(k) + ".y");
  std::vector<double> te, tb, ts, tk;
  blocksim::Result r;
  Hand hb, hs, hk;
  double peak = 0;
  for (int k = 0; k < reps; ++k) {  // interleaved, so drifts of the machine hit all alike
    double base = bench::reset_peak_memory();
    auto t0 = clock_type::now();
    r = blocksim::simulate(m, o);
    te.push_back(seconds_since(t0));
    peak = bench::peak_memory_mib() - base;
    hand_base = bench::reset_peak_memory();
    t0 = clock_type::now();
    hb = handwritten(false);
    tb.push_back(seconds_since(t0));
    hand_base = bench::reset_peak_memory();
    t0 = clock_type::now();
    hs = handwritten(true);
    ts.push_back(seconds_since(t0));
    hand_base = bench::reset_peak_memory();
    t0 = clock_type::now();
    hk = handwritten(false, true);
    tk.push_back(seconds_since(t0));
  }
  double diff = 0;
  for (int l = 0; l < kLoops; ++l) {
    const auto col = r.column(o.log[l]);
    for (std::size_t i = 0; i < col.size(); ++i)
      diff = std::max(diff, std::fabs(col[i] - hb.angles[i * kLoops + l]));
  }
  const double e = median(te), b_ = median(tb), s_ = median(ts), k_ = median(tk),
               best = std::min(b_, s_);
  std::printf(
      "%d DC-motor PI loops side by side (%d states), t = [0, 0.5] s, 501 outputs of %d angles, "
      "rtol 1e-6, atol 1e-9, median of %d\n",
      kLoops, m.num_states(), kLoops, reps);
  std::printf("  compile: %.4f s\n", compile);
  std::printf("  %-22s %8.4f s  %6ld steps %5ld jac %7ld rhs  %6.1f MiB  (%s; %s)\n", "blocksim", e,
              r.stats.steps, r.stats.jac_evals, r.stats.rhs_evals, peak, r.linear_solver.c_str(),
              r.jacobian.c_str());
  std::printf("  %-22s %8.4f s  %6ld steps %5ld jac %7ld rhs  %6.1f MiB\n", "hand-written, band",
              b_, hb.steps, hb.jac, hb.rhs, hb.peak_mib);
  std::printf("  %-22s %8.4f s  %6ld steps %5ld jac %7ld rhs  %6.1f MiB\n", "hand-written, KLU", s_,
              hs.steps, hs.jac, hs.rhs, hs.peak_mib);
  std::printf("  %-22s %8.4f s  %6ld steps (same results bitwise: %s)\n",
              "hand-written, band, engine's kernels", k_, hk.steps,
              hk.angles == hb.angles && hk.steps == hb.steps ? "yes" : "NO");
  std::printf("  ratio blocksim / faster hand-written: %.3f\n", e / best);
  std::printf("  ratio blocksim / hand-written band with the engine's kernels: %.3f\n", e / k_);
  std::printf("  (MiB: resident memory the run added at its peak, results included)\n");
  std::printf("  max |angle difference| (blocksim - hand-written band): %.2e\n", diff);
  return 0;
}

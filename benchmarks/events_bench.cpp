// Events at scale: M independent relay loops in one diagram, N = 2M zero-crossing functions
// (N = 10, 100, 1,000, 10,000). Loop k: x' = (2 v - x) / tau_k (a TransferFunction 2/(tau_k s + 1))
// under a Relay of -x with hysteresis: v = +1 once x falls to -0.5, v = -1 once it rises to 0.5,
// starting at x = 0, v = -1; tau_k = 1 + k/M, so the loops switch at different times and every
// event is one loop's. t in [0, 2] s: about 1.3 events per loop and second, so the events grow
// with N as well, and the total cost with N^2 (CVODE evaluates every root function at every
// step and every root-finding iteration: that part is O(N) per event for any program).
// Against a hand-written C++ program calling CVODE with the same 2M root functions, the same
// mode flips and a CVodeReInit at each event, band LU (diagonal) with the exact Jacobian.
// Prints time, events, steps and root-function evaluations of both, their ratio, and the growth
// exponent of each from N = 1,000 to 10,000.
//
//   bench_events [repetitions]
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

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
#include "timing.hpp"

namespace {

using bench::clock_type;
using bench::median;
using bench::seconds_since;

constexpr double kEnd = 2.0, kLevel = 0.5;

double tau(int k, int loops) { return 1.0 + static_cast<double>(k) / loops; }

blocksim::Diagram relay_loops(int loops) {
  blocksim::Diagram d;
  for (int k = 0; k < loops; ++k) {
    const std::string s = std::to_string(k);
    d.add("Gain", "neg" + s, {{"k", -1.0}});
    d.add("Relay", "relay" + s,
          {{"on_point", kLevel}, {"off_point", -kLevel}, {"on_value", 1.0}, {"off_value", -1.0}});
    d.add("TransferFunction", "lag" + s, {{"num", {2.0}}, {"den", {tau(k, loops), 1.0}}});
    d.connect("lag" + s + ".y", "neg" + s + ".u");
    d.connect("neg" + s + ".y", "relay" + s + ".u");
    d.connect("relay" + s + ".y", "lag" + s + ".u");
  }
  return d;
}

struct Loops {
  int n;
  std::vector<double> v;  // the relays' outputs
  long root_evals = 0;
};

int rhs(sunrealtype, N_Vector y, N_Vector ydot, void* data) {
  const auto& p = *static_cast<Loops*>(data);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  for (int k = 0; k < p.n; ++k) dx[k] = (2.0 * p.v[k] - x[k]) / tau(k, p.n);
  return 0;
}

// The relay's two switching functions on its input u = -x: u - on_point, u - off_point.
int roots(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
  auto& p = *static_cast<Loops*>(data);
  ++p.root_evals;
  const double* x = N_VGetArrayPointer(y);
  for (int k = 0; k < p.n; ++k) {
    g[2 * k] = -x[k] - kLevel;
    g[2 * k + 1] = -x[k] + kLevel;
  }
  return 0;
}

int jacobian(sunrealtype, N_Vector, N_Vector, SUNMatrix A, void* data, N_Vector, N_Vector,
             N_Vector) {
  const auto& p = *static_cast<Loops*>(data);
  for (int k = 0; k < p.n; ++k)
    SM_COLUMN_ELEMENT_B(SUNBandMatrix_Column(A, k), k, k) = -1.0 / tau(k, p.n);
  return 0;
}

void check(int flag) {
  if (flag < 0) throw std::runtime_error("CVODE failed: " + std::to_string(flag));
}

struct Hand {
  long events = 0, steps = 0, root_evals = 0;
  double x_end = 0;  // loop 0's state at the end
};

Hand handwritten(int loops) {
  Loops p{loops, std::vector<double>(loops, -1.0)};
  SUNContext ctx;
  check(SUNContext_Create(nullptr, &ctx));
  N_Vector y = N_VNew_Serial(loops, ctx);
  N_VConst(0.0, y);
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
  check(CVodeSetStopTime(mem, kEnd));
  std::vector<int> found(2 * loops);
  Hand h;
  long steps_before = 0;
  for (sunrealtype t = 0; t < kEnd;) {
    const int flag = CVode(mem, kEnd, y, &t, CV_NORMAL);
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
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(a);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::printf(
      "M relay loops (N = 2M zero-crossing functions), t = [0, %g] s, rtol 1e-6, atol 1e-9, "
      "BDF; median of %d (one run at N = 10,000); hand-written: CVODE root functions, band LU\n",
      kEnd, reps);
  std::printf("%7s %9s %9s %7s %8s %8s %9s %9s %7s %11s\n", "N", "blocksim", "hand", "ratio",
              "events", "h.events", "steps", "h.steps", "h.g", "|dx_end|");
  double t_engine[2] = {0, 0}, t_hand[2] = {0, 0};
  for (const int n : {10, 100, 1000, 10000}) {
    const int loops = n / 2;
    const blocksim::Model m(relay_loops(loops));
    blocksim::SimOptions o;
    o.t_end = kEnd;
    o.max_step = 0;  // unlimited, as in the hand-written program
    o.output_step = kEnd / 100;
    o.rtol = 1e-6;
    o.atol = 1e-9;
    o.log = {"lag0.y"};
    const int r = n >= 10000 ? 1 : reps;
    std::vector<double> te, th;
    blocksim::Result res;
    Hand h;
    for (int k = 0; k < r; ++k) {
      auto t0 = clock_type::now();
      res = blocksim::simulate(m, o);
      te.push_back(seconds_since(t0));
      t0 = clock_type::now();
      h = handwritten(loops);
      th.push_back(seconds_since(t0));
    }
    const double e = median(te), hw = median(th);
    std::printf("%7d %8.4fs %8.4fs %7.3f %8ld %8ld %9ld %9ld %7ld %11.2e\n", n, e, hw, e / hw,
                res.stats.zero_crossings, h.events, res.stats.steps, h.steps, h.root_evals,
                std::fabs(res.column("lag0.y").back() - h.x_end));
    if (n == 1000) t_engine[0] = e, t_hand[0] = hw;
    if (n == 10000) t_engine[1] = e, t_hand[1] = hw;
  }
  std::printf(
      "growth exponent of the run time from N = 1,000 to 10,000: blocksim %.3f, "
      "hand-written %.3f (2 would be events x root functions, both growing with N)\n",
      std::log10(t_engine[1] / t_engine[0]), std::log10(t_hand[1] / t_hand[0]));
  return 0;
}

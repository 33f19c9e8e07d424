// Many loops in one model: 200 independent copies of the paper's E1 DC-motor PI loop
// (diagrams/paper/e1_pid.json: TransferFunction plant (22) + PID, Kp from 12 to 22 across the
// loops, Ki = 200), t in [0, 0.5] s, 501 outputs of every angle, rtol 1e-6, atol 1e-9, BDF; the
// Jacobian is block-diagonal. Against a hand-written C++ program that calls CVODE directly on
// the same 800 equations with the exact Jacobian, once with band LU (half-bandwidths 3) and
// once with KLU; the ratio is to the faster. Prints time, steps, RHS and Jacobian evaluations
// and peak memory of each, and the time of each on Debian's libsundials (handwritten_debian).
//
//   bench_loops [repetitions]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "handwritten.hpp"
#include "timing.hpp"

namespace {

using bench::clock_type;
using bench::median;
using bench::seconds_since;

constexpr int kLoops = 200;
constexpr double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274, ki = 200.0;

double kp(int k) { return handwritten::loops_kp(k, kLoops); }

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
  std::vector<double> te, tb, ts;
  blocksim::Result r;
  handwritten::Loops hb, hs;
  double peak = 0, band_mib = 0, klu_mib = 0;
  for (int k = 0; k < reps; ++k) {  // interleaved, so drifts of the machine hit all alike
    double base = bench::reset_peak_memory();
    auto t0 = clock_type::now();
    r = blocksim::simulate(m, o);
    te.push_back(seconds_since(t0));
    peak = bench::peak_memory_mib() - base;
    base = bench::reset_peak_memory();
    t0 = clock_type::now();
    hb = handwritten::run_loops(kLoops, false);
    tb.push_back(seconds_since(t0));
    band_mib = bench::peak_memory_mib() - base;
    base = bench::reset_peak_memory();
    t0 = clock_type::now();
    hs = handwritten::run_loops(kLoops, true);
    ts.push_back(seconds_since(t0));
    klu_mib = bench::peak_memory_mib() - base;
  }
  const bench::Reference deb_band =
      bench::debian_reference(reps, "loops " + std::to_string(kLoops) + " 0");
  const bench::Reference deb_klu =
      bench::debian_reference(reps, "loops " + std::to_string(kLoops) + " 1");
  double diff = 0;
  for (int l = 0; l < kLoops; ++l) {
    const auto col = r.column(o.log[l]);
    for (std::size_t i = 0; i < col.size(); ++i)
      diff = std::max(diff, std::fabs(col[i] - hb.angles[i * kLoops + l]));
  }
  const double e = median(te), b_ = median(tb), s_ = median(ts), best = std::min(b_, s_);
  std::printf(
      "%d DC-motor PI loops side by side (%d states), t = [0, 0.5] s, 501 outputs of %d angles, "
      "rtol 1e-6, atol 1e-9, median of %d\n",
      kLoops, m.num_states(), kLoops, reps);
  std::printf("  compile: %.4f s\n", compile);
  std::printf("  %-22s %8.4f s  %6ld steps %5ld jac %7ld rhs  %6.1f MiB  (%s; %s)\n", "blocksim", e,
              r.stats.steps, r.stats.jac_evals, r.stats.rhs_evals, peak, r.linear_solver.c_str(),
              r.jacobian.c_str());
  std::printf(
      "  %-22s %8.4f s  %6ld steps %5ld jac %7ld rhs  %6.1f MiB  (on Debian's SUNDIALS %.4f s)\n",
      "hand-written, band", b_, hb.steps, hb.jac_evals, hb.rhs_evals, band_mib, deb_band.seconds);
  std::printf(
      "  %-22s %8.4f s  %6ld steps %5ld jac %7ld rhs  %6.1f MiB  (on Debian's SUNDIALS %.4f s)\n",
      "hand-written, KLU", s_, hs.steps, hs.jac_evals, hs.rhs_evals, klu_mib, deb_klu.seconds);
  std::printf("  ratio blocksim / faster hand-written: %.3f\n", e / best);
  std::printf("  (MiB: resident memory the run added at its peak, results included)\n");
  std::printf("  max |angle difference| (blocksim - hand-written band): %.2e\n", diff);
  return 0;
}

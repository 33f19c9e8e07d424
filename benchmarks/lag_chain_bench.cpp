// Large diagrams: a chain of N first-order lags 1/(s + 1) (TransferFunction blocks) driven by a
// unit step, t in [0, 10] s, 101 outputs of the last lag, rtol 1e-6, atol 1e-9, BDF, for
// N = 10, 100, 1000, 10000; against a hand-written C++ program that calls CVODE directly with
// a band linear solver (upper 0, lower 1) and the exact Jacobian on the same equations
// x_i' = x_{i-1} - x_i. Prints the time to load the chain's JSON and compile it, the run time,
// steps, RHS and Jacobian evaluations and peak memory of each, the ratio, and the growth
// exponent of the run time from N = 1000 to 10000. "debian" is the hand-written program on
// Debian's libsundials (handwritten_debian).
//
//   bench_lag_chain [repetitions]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "handwritten.hpp"
#include "timing.hpp"

namespace {

using bench::clock_type;
using bench::median;
using bench::seconds_since;

// The chain as a diagram file's text, as a user would load it.
std::string chain_json(int n) {
  std::string s =
      R"({"version": 1, "blocks": [{"name": "ref", "type": "Step", "params": {"time": 0}})";
  for (int i = 1; i <= n; ++i)
    s += R"(, {"name": "lag)" + std::to_string(i) +
         R"(", "type": "TransferFunction", "params": {"num": [1], "den": [1, 1]}})";
  s += R"(], "connections": [["ref.y", "lag1.u"])";
  for (int i = 2; i <= n; ++i)
    s += R"(, ["lag)" + std::to_string(i - 1) + R"(.y", "lag)" + std::to_string(i) + R"(.u"])";
  return s + "]}";
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  std::printf(
      "chain of N lags 1/(s+1), step input, t = [0, 10] s, 101 outputs, rtol 1e-6, "
      "atol 1e-9, median of %d; hand-written: band LU with the exact Jacobian\n",
      reps);
  std::printf("%6s %8s %8s %7s %9s %9s %6s %9s %6s %4s %6s %6s %4s %7s %7s  %s\n", "N", "load",
              "compile", "mod.MiB", "blocksim", "hand", "ratio", "debian", "steps", "jac", "rhs",
              "h.stp", "h.jac", "MiB", "h.MiB", "solver / jacobian");
  double t1000 = 0, t10000 = 0;
  for (int n : {10, 100, 1000, 10000}) {
    const std::string text = chain_json(n);
    std::vector<double> tl, tc, te, th;
    blocksim::Result r;
    handwritten::Chain h;
    double peak = 0, model_mib = 0, hand_mib = 0;
    blocksim::SimOptions o;
    o.t_end = 10;
    o.max_step = 0;  // unlimited, as in the hand-written program
    o.output_step = 0.1;
    o.rtol = 1e-6;
    o.atol = 1e-9;
    o.log = {"lag" + std::to_string(n) + ".y"};
    for (int k = 0; k < reps; ++k) {
      const double before = bench::current_memory_mib();
      auto t0 = clock_type::now();
      const blocksim::DiagramFile f =
          blocksim::load_diagram_json(blocksim::parse_json_text(text, "chain"), "chain");
      tl.push_back(seconds_since(t0));
      t0 = clock_type::now();
      const blocksim::Model m(f.diagram);
      tc.push_back(seconds_since(t0));
      if (k == 0) model_mib = bench::current_memory_mib() - before;  // diagram file + model
      const double base = bench::reset_peak_memory();
      t0 = clock_type::now();
      r = blocksim::simulate(m, o);
      te.push_back(seconds_since(t0));
      peak = bench::peak_memory_mib() - base;
      const double hand_base = bench::reset_peak_memory();
      t0 = clock_type::now();
      h = handwritten::run_lag_chain(n);
      th.push_back(seconds_since(t0));
      hand_mib = bench::peak_memory_mib() - hand_base;
    }
    const double e = median(te), hw = median(th);
    const bench::Reference deb = bench::debian_reference(reps, "lag_chain " + std::to_string(n));
    if (n == 1000) t1000 = e;
    if (n == 10000) t10000 = e;
    std::printf(
        "%6d %7.4fs %7.4fs %7.1f %8.4fs %8.4fs %6.3f %8.4fs %6ld %4ld %6ld %6ld %4ld %7.1f %7.1f  "
        "%s / %s\n",
        n, median(tl), median(tc), model_mib, e, hw, e / hw, deb.seconds, r.stats.steps,
        r.stats.jac_evals, r.stats.rhs_evals, h.steps, h.jac_evals, peak, hand_mib,
        r.linear_solver.c_str(), r.jacobian.c_str());
    const double diff = std::fabs(r.column(o.log[0]).back() - h.last);
    if (diff > 1e-5) std::printf("  (last output differs by %.2e)\n", diff);
  }
  std::printf("growth exponent of the run time from N = 1000 to 10000: %.3f\n",
              std::log(t10000 / t1000) / std::log(10.0));
  std::printf(
      "(mod.MiB: resident memory of the loaded diagram file and compiled model; MiB: what the "
      "run added at its peak, results included)\n");
  return 0;
}

// Events at scale: M independent relay loops in one diagram, N = 2M zero-crossing functions
// (N = 10, 100, 1,000, 10,000). Loop k: x' = (2 v - x) / tau_k (a TransferFunction 2/(tau_k s + 1))
// under a Relay of -x with hysteresis: v = +1 once x falls to -0.5, v = -1 once it rises to 0.5,
// starting at x = 0, v = -1; tau_k = 1 + k/M, so the loops switch at different times and every
// event is one loop's. t in [0, 2] s: about 1.3 events per loop and second, so the events grow
// with N as well, and the total cost with N^2 (CVODE evaluates every root function at every
// step and every root-finding iteration: that part is O(N) per event for any program).
// Against a hand-written C++ program calling CVODE with the same 2M root functions, the same
// mode flips and a CVodeReInit at each event, band LU (diagonal) with the exact Jacobian.
// Prints time, events, steps and root-function evaluations of both, their ratio, the
// hand-written program's time on Debian's libsundials (up to N = 1,000), and the growth
// exponent of each from N = 1,000 to 10,000.
//
//   bench_events [repetitions]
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

constexpr double kEnd = 2.0, kLevel = 0.5;

double tau(int k, int loops) { return handwritten::relay_tau(k, loops); }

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

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::printf(
      "M relay loops (N = 2M zero-crossing functions), t = [0, %g] s, rtol 1e-6, atol 1e-9, "
      "BDF; median of %d (one run at N = 10,000); hand-written: CVODE root functions, band LU\n",
      kEnd, reps);
  std::printf("%7s %9s %9s %7s %9s %8s %8s %9s %9s %7s %11s\n", "N", "blocksim", "hand", "ratio",
              "debian", "events", "h.events", "steps", "h.steps", "h.g", "|dx_end|");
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
    handwritten::Relays h;
    for (int k = 0; k < r; ++k) {
      auto t0 = clock_type::now();
      res = blocksim::simulate(m, o);
      te.push_back(seconds_since(t0));
      t0 = clock_type::now();
      h = handwritten::run_relays(loops, kEnd, kLevel);
      th.push_back(seconds_since(t0));
    }
    const double e = median(te), hw = median(th);
    // On Debian's library N = 10,000 takes about 40 s: shown up to 1,000.
    const std::string args = "relays " + std::to_string(loops) + " " + std::to_string(kEnd) + " " +
                             std::to_string(kLevel);
    const bench::Reference deb = n > 1000 ? bench::Reference{} : bench::debian_reference(r, args);
    std::printf("%7d %8.4fs %8.4fs %7.3f %8.4fs %8ld %8ld %9ld %9ld %7ld %11.2e\n", n, e, hw,
                e / hw, deb.seconds, res.stats.zero_crossings, h.events, res.stats.steps, h.steps,
                h.root_evals, std::fabs(res.column("lag0.y").back() - h.x_end));
    if (n == 1000) t_engine[0] = e, t_hand[0] = hw;
    if (n == 10000) t_engine[1] = e, t_hand[1] = hw;
  }
  std::printf(
      "growth exponent of the run time from N = 1,000 to 10,000: blocksim %.3f, "
      "hand-written %.3f (2 would be events x root functions, both growing with N)\n",
      std::log10(t_engine[1] / t_engine[0]), std::log10(t_hand[1] / t_hand[0]));
  return 0;
}

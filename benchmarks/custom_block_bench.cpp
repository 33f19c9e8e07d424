// A plugin block vs a built-in block of the same work (y = 2 u): x' = -x through a chain of 20
// doublers and one gain of -2^-20, simulated to t = 20 s. Prints the medians and the ratio.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/simulator.hpp"

namespace {

blocksim::Diagram chain(bool plugin) {
  blocksim::Diagram d;
  d.add("Integrator", "x", {{"x0", {1.0}}});
  std::string prev = "x.y";
  for (int i = 0; i < 20; ++i) {
    const std::string name = "d" + std::to_string(i);
    if (plugin)
      d.add("TestDoubler", name);
    else
      d.add("Gain", name, {{"k", 2.0}});
    d.connect(prev, name + ".u");
    prev = name + ".y";
  }
  d.add("Gain", "back", {{"k", -1.0 / (1 << 20)}});
  d.connect(prev, "back.u");
  d.connect("back.y", "x.u");
  return d;
}

double median_us(const blocksim::Model& m, const blocksim::SimOptions& o, int reps) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    blocksim::simulate(m, o);
    t.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(3, std::atoi(argv[1])) : 101;
  blocksim::load_plugin(TEST_GOOD_PLUGIN);
  blocksim::SimOptions o;
  o.t_end = 20;
  o.max_step = 0;  // unlimited, as in the benchmarks against hand-written programs
  o.output_step = 0.01;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.log = {"x.y"};
  const blocksim::Model builtin(chain(false)), plugin(chain(true));
  const auto rb = blocksim::simulate(builtin, o), rp = blocksim::simulate(plugin, o);
  const double tb = median_us(builtin, o, reps), tp = median_us(plugin, o, reps);
  std::printf("chain of 20 y = 2u blocks in x' = -x (%ld RHS evaluations each run, results %s)\n",
              rb.stats.rhs_evals, rb.column("x.y") == rp.column("x.y") ? "identical" : "DIFFER");
  std::printf(
      "  built-in Gain      : median %8.1f us\n  plugin TestDoubler : median %8.1f us\n"
      "  ratio plugin / built-in: %.3f\n",
      tb, tp, tp / tb);
  return 0;
}

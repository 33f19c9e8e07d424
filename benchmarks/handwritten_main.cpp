// handwritten_debian: the hand-written programs (handwritten.hpp) linked to Debian's libsundials,
// run by the benchmarks as a child process (bench::debian_reference in timing.hpp), since one
// process cannot hold two builds of the same SUNDIALS symbols.
//
//   handwritten_debian REPS dc_motor EXACT_JACOBIAN
//   handwritten_debian REPS ensemble CASES THREADS EXACT_JACOBIAN   (kp evenly in [12, 22])
//   handwritten_debian REPS lag_chain N
//   handwritten_debian REPS loops LOOPS SPARSE
//   handwritten_debian REPS relays LOOPS T_END LEVEL
//
// prints "median_seconds steps" (steps of the last run; of all runs for the ensemble).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "handwritten.hpp"
#include "timing.hpp"

namespace {

long run(const std::string& problem, char** a, int n) {
  using namespace handwritten;
  auto arg = [&](int i) {
    if (i >= n) throw std::invalid_argument("missing argument " + std::to_string(i + 1));
    return std::atof(a[i]);
  };
  auto count = [&](int i, int least) {  // a size argument: a whole number >= least
    const double v = arg(i);
    if (!(v >= least && v <= 1e7) || v != static_cast<long>(v))
      throw std::invalid_argument("argument " + std::to_string(i + 1) + " must be a whole number " +
                                  ">= " + std::to_string(least));
    return static_cast<int>(v);
  };
  if (problem == "dc_motor") return run_dc_motor(0.5, 1e-3, 17.0, false, arg(0) != 0).steps;
  if (problem == "ensemble") {
    const int cases = count(0, 2);
    std::vector<double> kp;
    for (int i = 0; i < cases; ++i) kp.push_back(loops_kp(i, cases));  // evenly in [12, 22]
    run_dc_motor_ensemble(kp, count(1, 1), arg(2) != 0);
    return cases;
  }
  if (problem == "lag_chain") return run_lag_chain(count(0, 1)).steps;
  if (problem == "loops") return run_loops(count(0, 2), arg(1) != 0).steps;
  if (problem == "relays") return run_relays(count(0, 1), arg(1), arg(2)).steps;
  throw std::invalid_argument("unknown problem \"" + problem + "\"");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: handwritten_debian REPS PROBLEM [ARGS...]\n");
    return 2;
  }
  try {
    const int reps = std::max(1, std::atoi(argv[1]));
    std::vector<double> times;
    long steps = 0;
    for (int k = 0; k < reps; ++k) {
      const auto t0 = bench::clock_type::now();
      steps = run(argv[2], argv + 3, argc - 3);
      times.push_back(bench::seconds_since(t0));
    }
    std::printf("%.9g %ld\n", bench::median(times), steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "handwritten_debian: %s\n", e.what());
    return 1;
  }
  return 0;
}

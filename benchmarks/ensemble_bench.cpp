// B3: an ensemble of 1000 runs of the paper's DC-motor PI loop (diagrams/paper/e1_pid.json,
// TransferFunction + PID) with Kp ~ U[12, 22] (seed 1), t in [0, 0.5] s, 501 outputs of the
// angle, rtol 1e-6, atol 1e-9, and the overshoot of every case (exact: the peak located at a
// zero of the speed), against a hand-written C++ program that calls CVODE directly for the same
// 1000 runs, serially and on 2 threads. Prints the median times of each and the ratios.
//
//   bench_ensemble [repetitions] [cases]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "blocksim/diagram_file.hpp"
#include "blocksim/ensemble/ensemble.hpp"
#include "handwritten.hpp"
#include "timing.hpp"

namespace {

using bench::clock_type;
using bench::median;
using bench::seconds_since;

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const long n = argc > 2 ? std::max(2, std::atoi(argv[2])) : 1000;
  using namespace blocksim;
  DiagramFile f =
      load_diagram_file(std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/paper/e1_pid.json");
  f.options.t_end = 0.5;
  f.options.output_step = 1e-3;
  f.options.rtol = 1e-6;
  f.options.atol = 1e-9;
  const CaseTable cases = sample({{"Kp", parse_distribution("uniform(12, 22)")}}, n, 1);
  std::vector<double> kp;
  for (const auto& row : cases.rows) kp.push_back(row[0].get<double>());

  EnsembleSpec spec;
  spec.metrics = {"motor.y"};
  spec.step.derivative = "motor.dy";
  spec.traces = {"motor.y"};
  for (int j = 0; j <= 500; ++j) spec.trace_times.push_back(1e-3 * j);

  std::vector<double> t_ens1, t_ens2, t_hand1, t_hand2;
  EnsembleResult r;
  std::vector<double> h;
  for (int k = 0; k < reps; ++k) {  // interleaved, so drifts of the machine hit all alike
    auto t0 = clock_type::now();
    spec.jobs = 1;
    r = run_ensemble(f, cases, spec);
    t_ens1.push_back(seconds_since(t0));
    t0 = clock_type::now();
    spec.jobs = 2;
    r = run_ensemble(f, cases, spec);
    t_ens2.push_back(seconds_since(t0));
    t0 = clock_type::now();
    h = handwritten::run_dc_motor_ensemble(kp, 1, true);
    t_hand1.push_back(seconds_since(t0));
    t0 = clock_type::now();
    h = handwritten::run_dc_motor_ensemble(kp, 2, true);
    t_hand2.push_back(seconds_since(t0));
  }
  double max_diff = 0;
  long steps = 0;
  const std::size_t nm = r.metric_columns.size();
  for (long i = 0; i < n; ++i) {
    max_diff = std::max(max_diff, std::fabs(r.metrics[static_cast<std::size_t>(i) * nm] -
                                            h[static_cast<std::size_t>(i)]));
    steps += r.steps[static_cast<std::size_t>(i)];
  }
  const double e1 = median(t_ens1), e2 = median(t_ens2), h1 = median(t_hand1), h2 = median(t_hand2);
  std::printf(
      "B3: %ld DC-motor PI runs, Kp ~ U[12, 22] (seed 1), 501 outputs, overshoot per case, "
      "median of %d\n",
      n, reps);
  const bench::Reference deb =
      bench::debian_reference(reps, "ensemble " + std::to_string(n) + " 1 1");
  std::printf("  hand-written CVODE, serial   : %8.3f s  (on Debian's SUNDIALS %.3f s)\n", h1,
              deb.seconds);
  std::printf("  hand-written CVODE, 2 threads: %8.3f s  (speed-up %.2f)\n", h2, h1 / h2);
  std::printf("  blocksim ensemble, serial    : %8.3f s  (%ld ok, %.0f steps per case)\n", e1,
              static_cast<long>(r.count(CaseStatus::Ok)), static_cast<double>(steps) / n);
  std::printf("  blocksim ensemble, 2 threads : %8.3f s  (speed-up %.2f)\n", e2, e1 / e2);
  std::printf("  ratio ensemble / hand-written: serial %.3f, 2 threads %.3f\n", e1 / h1, e2 / h2);
  std::printf("  max |overshoot difference| between the two: %.2e\n", max_diff);
  return 0;
}

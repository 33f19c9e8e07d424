// Engine vs hand-written CVODE on the paper's DC-motor PI loop (t in [0, 0.5] s, output every
// 1 ms, rtol 1e-6, atol 1e-9, BDF + dense LU). Prints the median time of each, the ratio, the
// agreement of the two results, and the peak memory of each in a fresh process.
//
//   bench_dc_motor [repetitions]            run the comparison
//   bench_dc_motor --memory MODE            (internal) one run, then print this process's peak RSS
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "dc_motor_model.hpp"
#include "handwritten.hpp"
#include "timing.hpp"

namespace {

blocksim::SimOptions options(double t_end) {
  blocksim::SimOptions opt;
  opt.t_end = t_end;
  opt.max_step = 0;                      // unlimited, as in the hand-written program
  opt.output_step = 1e-3 * t_end / 0.5;  // always 501 samples
  opt.rtol = 1e-6;
  opt.atol = 1e-9;
  opt.log = {"angle.y"};
  return opt;
}

// The same loop with library blocks: TransferFunction plant + PID controller.
blocksim::Diagram tf_pid_loop() {
  const dc_motor::Params p;
  blocksim::Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("PID", "pid", {{"kp", p.kp}, {"ki", p.ki}});
  d.add("TransferFunction", "angle",
        {{"num", {p.K}}, {"den", {p.J * p.L, p.J * p.R + p.b * p.L, p.b * p.R + p.K * p.K, 0.0}}});
  d.connect("ref.y", "pid.r");
  d.connect("angle.y", "pid.y");
  d.connect("pid.u", "angle.u");
  return d;
}

using bench::median;

long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// Runs `self --memory mode` in a fresh process and returns the peak RSS it reports.
long measure_in_child(const char* self, const char* mode) {
  int fd[2];
  if (pipe(fd) != 0) return -1;
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fd[1], STDOUT_FILENO);
    close(fd[0]);
    execl(self, self, "--memory", mode, static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fd[1]);
  char buf[64] = {0};
  const ssize_t n = read(fd[0], buf, sizeof buf - 1);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return n > 0 ? std::atol(buf) : -1;
}

int memory_mode(const std::string& mode) {
  if (mode == "engine") {
    blocksim::simulate(dc_motor::pi_loop(), options(0.5));
  } else if (mode == "engine-long") {  // 100x the simulated time, same number of samples
    blocksim::simulate(dc_motor::pi_loop(), options(50.0));
  } else if (mode == "handwritten") {
    handwritten::run_dc_motor(0.5, 1e-3, dc_motor::Params{}.kp, false, true);
  } else if (mode != "baseline") {
    return 2;
  }
  std::printf("%ld\n", peak_rss_kib());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--memory") == 0) return memory_mode(argv[2]);
  const int reps = argc > 1 ? std::max(3, std::atoi(argv[1])) : 201;
  using clock = std::chrono::steady_clock;
  const double kp = dc_motor::Params{}.kp;

  const blocksim::Model model(dc_motor::pi_loop());  // compile once, as a user re-running would
  const blocksim::SimOptions opt = options(0.5);
  const blocksim::Model tf_model(tf_pid_loop());
  std::vector<double> t_engine, t_exact, t_dq, t_engine_compile, t_tf;
  blocksim::Result rt;
  blocksim::Result r;
  handwritten::DcMotor h, hq;
  auto us = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  };
  for (int i = 0; i < reps; ++i) {  // interleaved, so drifts of the machine hit all alike
    auto t0 = clock::now();
    r = blocksim::simulate(model, opt);
    auto t1 = clock::now();
    h = handwritten::run_dc_motor(0.5, 1e-3, kp, false, true);
    auto t2 = clock::now();
    hq = handwritten::run_dc_motor(0.5, 1e-3, kp, false, false);
    auto t3 = clock::now();
    blocksim::simulate(dc_motor::pi_loop(), opt);
    auto t4 = clock::now();
    rt = blocksim::simulate(tf_model, opt);
    auto t5 = clock::now();
    t_engine.push_back(us(t0, t1));
    t_exact.push_back(us(t1, t2));
    t_dq.push_back(us(t2, t3));
    t_engine_compile.push_back(us(t3, t4));
    t_tf.push_back(us(t4, t5));
  }
  double max_diff = 0;
  const auto angle = r.column("angle.y");
  for (std::size_t i = 0; i < angle.size() && i < h.angle.size(); ++i)
    max_diff = std::max(max_diff, std::fabs(angle[i] - h.angle[i]));

  const double me = median(t_engine), mh = median(t_exact), mq = median(t_dq),
               mc = median(t_engine_compile), best = std::min(mh, mq);
  const bench::Reference deb_exact = bench::debian_reference(reps, "dc_motor 1");
  const bench::Reference deb_dq = bench::debian_reference(reps, "dc_motor 0");
  std::printf("DC-motor PI loop, t = [0, 0.5] s, 501 outputs, BDF, rtol 1e-6, atol 1e-9, %d runs\n",
              reps);
  std::printf(
      "  hand-written CVODE, exact Jacobian: median %9.1f us  (%ld steps, %ld RHS evaluations, "
      "%ld Jacobians); on Debian's SUNDIALS %9.1f us\n",
      mh, h.steps, h.rhs_evals, h.jac_evals, 1e6 * deb_exact.seconds);
  std::printf(
      "  hand-written CVODE, difference quotients: median %9.1f us  (%ld steps, %ld RHS "
      "evaluations, %ld Jacobians); on Debian's SUNDIALS %9.1f us\n",
      mq, hq.steps, hq.rhs_evals, hq.jac_evals, 1e6 * deb_dq.seconds);
  std::printf(
      "  blocksim (compiled): median %9.1f us  (%ld steps, %ld RHS evaluations, %ld Jacobians: "
      "%s)\n",
      me, r.stats.steps, r.stats.rhs_evals, r.stats.jac_evals, r.jacobian.c_str());
  std::printf("  blocksim (build + compile + run): median %9.1f us\n", mc);
  std::printf("  ratio engine / faster hand-written: %.3f   (build+compile+run: %.3f)\n", me / best,
              mc / best);
  // Both use exact Jacobians, but the engine's comes in a different order of the same sums, so
  // the last bits differ and BDF's step control may take a few more or fewer steps: per step,
  // the engine's own overhead shows without that noise.
  std::printf("  per step: hand-written %.3f us, blocksim %.3f us, ratio %.3f\n", mh / h.steps,
              me / r.stats.steps, (me / r.stats.steps) / (mh / h.steps));
  std::printf("  max |angle difference| on the 1 ms grid: %.2e\n", max_diff);
  const double mt = median(t_tf);
  std::printf("  TransferFunction + PID blocks: median %9.1f us  (%ld steps)  ratio %.3f\n", mt,
              rt.stats.steps, mt / best);

  const long base = measure_in_child(argv[0], "baseline");
  const long eng = measure_in_child(argv[0], "engine");
  const long eng_long = measure_in_child(argv[0], "engine-long");
  const long hand = measure_in_child(argv[0], "handwritten");
  std::printf("peak RSS (fresh process; baseline with libraries loaded: %ld KiB)\n", base);
  std::printf("  hand-written CVODE : %ld KiB (+%ld)\n", hand, hand - base);
  std::printf("  blocksim           : %ld KiB (+%ld)\n", eng, eng - base);
  std::printf("  blocksim, 100x longer simulated time, same 501 samples: %ld KiB (+%ld)\n",
              eng_long, eng_long - base);
  return 0;
}

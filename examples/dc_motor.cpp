// Simulates the paper's DC-motor PI position loop and writes the results to a CSV file.
//   dc_motor_example [out.csv]
#include <cstdio>
#include <string>

#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "dc_motor_model.hpp"

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "dc_motor.csv";
  try {
    blocksim::SimOptions opt;
    opt.t_end = 0.5;
    opt.output_step = 1e-3;
    opt.rtol = 1e-6;
    opt.atol = 1e-9;
    opt.log = {"ref.y", "volt.y", "angle.y"};
    const blocksim::Result r = blocksim::simulate(dc_motor::pi_loop(), opt);
    r.write_csv(out);
    double peak = 0, t_peak = 0;
    const auto y = r.column("angle.y");
    for (std::size_t i = 0; i < y.size(); ++i)
      if (y[i] > peak) peak = y[i], t_peak = r.t[i];
    std::printf(
        "DC-motor PI loop: %zu samples, peak %.5f at t = %.4f s (1 ms grid), "
        "final %.6f; %ld steps, %ld RHS evaluations\nwrote %s\n",
        r.t.size(), peak, t_peak, y.back(), r.stats.steps, r.stats.rhs_evals, out.c_str());
  } catch (const blocksim::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

// The paper's DC-motor PI position loop (Section 3) from core blocks: overshoot 69.633% and
// peak time 0.016794 s (reference: closed-loop transfer function, 4 significant digits).
#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/simulator.hpp"
#include "dc_motor_model.hpp"

using namespace blocksim;

namespace {

struct Peak {
  double t, y;
  SolverStats stats;
};

Peak first_peak(Method method) {
  Diagram d = dc_motor::pi_loop();
  d.add("HitCrossing", "peak", {{"direction", "falling"}});
  d.connect("speed.y", "peak.u");  // theta' = w: the peak is where w falls through zero
  SimOptions opt;
  opt.method = method;
  opt.t_end = 0.03;
  opt.rtol = 1e-6;
  opt.atol = 1e-9;
  opt.log_events = true;
  opt.log = {"angle.y"};
  const Result r = simulate(d, opt);
  EXPECT_GE(r.events.size(), 1u);
  const double tp = r.events.at(0).t;
  const auto y = r.column("angle.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] == tp) return {tp, y[i], r.stats};
  ADD_FAILURE() << "no row at the event";
  return {tp, NAN, r.stats};
}

}  // namespace

TEST(DcMotor, BdfGivesPaperOvershootAndPeakTime) {
  const Peak p = first_peak(Method::Bdf);
  EXPECT_NEAR(100 * (p.y - 1.0), 69.633, 0.005);  // 4 significant digits
  EXPECT_NEAR(p.t, 0.016794, 0.0000005);
  EXPECT_GT(p.stats.jac_evals, 0);  // Newton with the dense Jacobian was used
}

TEST(DcMotor, AdamsAgreesWithBdf) {
  const Peak bdf = first_peak(Method::Bdf);
  const Peak adams = first_peak(Method::Adams);
  EXPECT_NEAR(adams.y, bdf.y, 1e-4);
  EXPECT_NEAR(adams.t, bdf.t, 1e-4);
}

TEST(DcMotor, SettlesToTheReference) {
  SimOptions opt;
  opt.t_end = 0.5;
  opt.output_step = 1e-3;
  opt.rtol = 1e-6;
  opt.atol = 1e-9;
  opt.log = {"angle"};
  const Result r = simulate(dc_motor::pi_loop(), opt);
  EXPECT_EQ(r.t.size(), 501u);
  EXPECT_DOUBLE_EQ(r.t.back(), 0.5);
  EXPECT_NEAR(r.column("angle.y").back(), 1.0, 1e-3);
}

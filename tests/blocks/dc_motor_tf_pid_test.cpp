// The paper's DC-motor PI loop (Section 3) with TransferFunction + PID: overshoot 69.633%,
// peak time 0.016794 s, the same figures as the loop built from integrators (core test).
#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"

using namespace blocksim;

TEST(DcMotorTfPid, PaperOvershootAndPeakTime) {
  const double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274;
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("PID", "pid", {{"kp", 17.0}, {"ki", 200.0}, {"kd", 0.0}});
  d.add("TransferFunction", "motor",
        {{"num", {K}},
         {"den", {J * L, J * R + b * L, b * R + K * K, 0.0}},
         {"output_derivative", true}});
  d.add("HitCrossing", "peak", {{"direction", "falling"}});
  d.connect("ref.y", "pid.r");
  d.connect("motor.y", "pid.y");
  d.connect("pid.u", "motor.u");
  d.connect("motor.dy", "peak.u");  // the peak: dy/dt falls through zero
  SimOptions opt;
  opt.t_end = 0.03;
  opt.rtol = 1e-6;
  opt.atol = 1e-9;
  opt.log_events = true;
  opt.log = {"motor.y"};
  const Result r = simulate(d, opt);
  ASSERT_GE(r.events.size(), 1u);
  const double tp = r.events[0].t;
  double yp = NAN;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] == tp) yp = r.column("motor.y")[i];
  EXPECT_NEAR(100 * (yp - 1), 69.633, 0.005);
  EXPECT_NEAR(tp, 0.016794, 0.0000005);
}

// Sliding-mode designs (design/include/blocksim/design/smc_design.hpp):
// - design_smc: the equations, the parameter names of SlidingModeController, and on the exact
//   inner-loop model the cascade settles (2 %) within t_s plus the reaching time, without
//   overshoot;
// - design_delay_robust_smc: geometric means (17), intervals from models, names of DelayRobustSMC;
// - parameter errors, matched by message.
#include "blocksim/design/smc_design.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "blocksim/diagram_file.hpp"
#include "blocksim/simulator.hpp"
#include "design/design_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace blocksim::design_test;

TEST(SmcDesign, DesignSmcEquationsAndNames) {
  const SecondOrderModel m{0.114449, 188.32, 0};
  const SmcDesign d = design_smc(m, 0.05, 0.5, 0.5);
  EXPECT_DOUBLE_EQ(d.lambda, std::log(50.0) / 0.05);
  EXPECT_DOUBLE_EQ(d.rho, 0.55);
  EXPECT_DOUBLE_EQ(d.layer_gain, 188.32 * 188.32 * 0.55 / 0.5);
  EXPECT_DOUBLE_EQ(d.tau, std::min(0.1 / 188.32, 0.3 / d.layer_gain));
  EXPECT_DOUBLE_EQ(d.error_bound, 0.5 / d.lambda);
  EXPECT_EQ(keys(d.params), param_names("SlidingModeController"));
  EXPECT_EQ(d.params["w_n"], 188.32);
  EXPECT_EQ(d.params["zeta"], 0.114449);
  EXPECT_EQ(d.params["lambda"], d.lambda);
  Diagram g;
  EXPECT_NO_THROW(g.add("SlidingModeController", "smc", d.params));
  // Ideal sign: no layer gain, tau from the loop's speed only.
  const SmcDesign ideal = design_smc(m, 0.05, 0.5, 0.0);
  EXPECT_TRUE(std::isinf(ideal.layer_gain));
  EXPECT_DOUBLE_EQ(ideal.tau, 0.1 / 188.32);
}

TEST(SmcDesign, DesignedSmcSettlesInTheTargetTimeOnTheModel) {
  // The SMC designed for t_s = 50 ms on the exact inner-loop model: the sliding dynamics
  // e' = -lambda e reach the 2 % band at t_s after the reaching phase, which lasts at most
  // (lambda - boundary) / (w_n^2 (rho - 0)) for a unit step (S(0) = lambda), here 0.5 ms.
  const double zeta = 0.114449, w_n = 188.32, t_s = 0.05;
  const SmcDesign d = design_smc({zeta, w_n, 0}, t_s, 1.0, 0.05);
  // ref -> smc -> plant (the TransportDelay with delay 0 passes its input through).
  Diagram c = delayed_loop(zeta, w_n, 0.0, 0.0, 0.0, 1.0, false);
  c.add("SlidingModeController", "smc", d.params);
  c.add("StepInfo", "si", {{"final", 1.0}});
  connect_all(c, {{"ref.y", "smc.y_ref"},
                  {"y.y", "smc.y"},
                  {"ydot.y", "smc.y_dot"},
                  {"smc.u", "delay.u"},
                  {"y.y", "si.u"},
                  {"ydot.y", "si.u_dot"}});
  const Result r = simulate(c, run_options(0.2, 1e-3, 1e-10, 1e-12));
  const double t_reach = d.lambda / (w_n * w_n * d.rho);
  EXPECT_LT(r.column("si.overshoot").back(), 1e-9);
  EXPECT_GT(r.column("si.settling_2").back(), t_s);
  EXPECT_LT(r.column("si.settling_2").back(), t_s + t_reach);
}

TEST(SmcDesign, DesignSmcParamErrors) {
  const SecondOrderModel m{0.1, 10, 0};
  EXPECT_THROW_MSG(design_smc(m, 0.0, 1, 0.1), ParamError, "\"settling_time\"", "must be > 0");
  EXPECT_THROW_MSG(design_smc(m, 1.0, -1, 0.1), ParamError, "\"disturbance_bound\"",
                   "must be >= 0");
  EXPECT_THROW_MSG(design_smc(m, 1.0, 1, -0.1), ParamError, "\"boundary\"", "must be >= 0");
  EXPECT_THROW_MSG(design_smc({0.1, 0.0, 0}, 1.0, 1, 0.1), ParamError, "\"w_n\"", "must be > 0");
  EXPECT_THROW_MSG(design_smc({-0.1, 10, 0}, 1.0, 1, 0.1), ParamError, "\"zeta\"", "must be >= 0");
}

TEST(SmcDesign, DelayRobustDesign) {
  const DelayRobustDesign d = design_delay_robust_smc({150, 230}, {0.08, 0.16}, 2, 20, 0.5);
  EXPECT_DOUBLE_EQ(d.w_n_nominal, std::sqrt(150.0 * 230.0));
  EXPECT_DOUBLE_EQ(d.zeta_nominal, std::sqrt(0.08 * 0.16));
  EXPECT_DOUBLE_EQ(d.beta, 230.0 / 150.0);
  EXPECT_EQ(keys(d.params), param_names("DelayRobustSMC"));
  EXPECT_EQ(d.params["w_n1"], 150.0);
  EXPECT_EQ(d.params["zeta_2"], 0.16);
  EXPECT_EQ(d.params["eta"], 20.0);
  Diagram g;
  EXPECT_NO_THROW(g.add("DelayRobustSMC", "smc", d.params));

  // From models identified at several step sizes: the spanned intervals.
  const DelayRobustDesign m =
      design_delay_robust_smc({{0.10, 200, 0.19}, {0.16, 150, 0.21}, {0.08, 230, 0.2}}, 2, 20, 0.5);
  EXPECT_EQ(m.params["w_n1"], 150.0);
  EXPECT_EQ(m.params["w_n2"], 230.0);
  EXPECT_EQ(m.params["zeta_1"], 0.08);
  EXPECT_EQ(m.params["zeta_2"], 0.16);
  EXPECT_DOUBLE_EQ(m.t_d.lo, 0.19);
  EXPECT_DOUBLE_EQ(m.t_d.hi, 0.21);

  EXPECT_THROW_MSG(design_delay_robust_smc({230, 150}, {0.08, 0.16}, 2, 20, 0.5), ParamError,
                   "\"w_n\"", "0 < w_n1 <= w_n2, got [230, 150]");
  EXPECT_THROW_MSG(design_delay_robust_smc({150, 230}, {0.08, 1.2}, 2, 20, 0.5), ParamError,
                   "\"zeta\"", "0 <= zeta_1 <= zeta_2 < 1");
  EXPECT_THROW_MSG(design_delay_robust_smc({150, 230}, {0.08, 0.16}, 0, 20, 0.5), ParamError,
                   "\"lambda\"", "must be > 0");
  EXPECT_THROW_MSG(design_delay_robust_smc({150, 230}, {0.08, 0.16}, 2, 0, 0.5), ParamError,
                   "\"eta\"", "must be > 0");
  EXPECT_THROW_MSG(design_delay_robust_smc(std::vector<SecondOrderModel>{}, 2, 20, 0.5), ParamError,
                   "\"models\"", "at least one");
}

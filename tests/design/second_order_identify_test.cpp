// Second-order identification (design/include/blocksim/design/second_order.hpp):
// - eq. (3) inverts the closed-form overshoot and peak time (1e-12), and gives the paper's
//   E1 model from its measured overshoot and peak time;
// - the least-squares fit recovers (zeta, w_n, t_d) from synthetic closed-form samples (1e-6)
//   and from a simulated second-order loop with a 0.2 s TransportDelay (1e-6);
// - parameter errors, matched by message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "blocksim/design/second_order.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/simulator.hpp"
#include "design/design_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace blocksim::design_test;

TEST(Identify, IdentifyInvertsTheClosedForm) {
  for (double zeta : {0.05, 0.114449, 0.3, 0.6, 0.9})
    for (double td : {0.0, 0.2}) {
      const double w_n = 17.0;
      const SecondOrderModel m =
          identify_from_overshoot(overshoot_of(zeta), td + peak_time_of(zeta, w_n), td);
      EXPECT_NEAR(m.zeta / zeta, 1.0, 1e-12) << zeta;
      EXPECT_NEAR(m.w_n / w_n, 1.0, 1e-12) << zeta;
      EXPECT_EQ(m.t_d, td);
    }
  // E1 (Section 3): M_p = 69.63 %, t_p = 0.01679 s -> delta = 0.11445, w_n = 188.31. Those
  // numbers are rounded: t_p to 1e-5 s (3e-4 relative, so w_n to +-0.06 rad/s), M_p to 1e-4
  // (zeta to +-1.5e-5).
  const SecondOrderModel e1 = identify_from_overshoot(0.6963, 0.01679);
  EXPECT_NEAR(e1.zeta, 0.11445, 2e-5);
  EXPECT_NEAR(e1.w_n, 188.31, 0.06);
}

TEST(Identify, IdentifyParamErrors) {
  EXPECT_THROW_MSG(identify_from_overshoot(0.0, 1.0), ParamError, "\"overshoot\"",
                   "must be in (0, 1)", "got 0");
  EXPECT_THROW_MSG(identify_from_overshoot(1.2, 1.0), ParamError, "\"overshoot\"", "got 1.2");
  EXPECT_THROW_MSG(identify_from_overshoot(0.2, 0.1, 0.1), ParamError, "\"t_peak\"",
                   "must be greater than dead_time = 0.1, got 0.1");
  EXPECT_THROW_MSG(identify_from_overshoot(0.2, 1.0, -0.1), ParamError, "\"dead_time\"",
                   "must be >= 0");
}

TEST(Identify, FitRecoversSyntheticParameters) {
  const double t_step = 0.5, y0 = 1.0, y1 = 3.0;
  for (bool delayed : {false, true}) {
    SCOPED_TRACE(delayed ? "with dead time" : "without");
    const SecondOrderModel truth{0.3, 12.0, delayed ? 0.25 : 0.0};
    std::vector<double> t, y;
    for (int i = 0; i <= 800; ++i) {
      t.push_back(0.005 * i);
      y.push_back(y0 + (y1 - y0) * second_order_step(truth, t.back() - t_step));
    }
    const SecondOrderFit fit = fit_second_order(t, y, y1, t_step, delayed, y0);
    EXPECT_TRUE(fit.converged);
    EXPECT_NEAR(fit.model.zeta / truth.zeta, 1.0, 1e-6);
    EXPECT_NEAR(fit.model.w_n / truth.w_n, 1.0, 1e-6);
    EXPECT_NEAR(fit.model.t_d, truth.t_d, 1e-6 * 0.25);
    EXPECT_LT(fit.rms, 1e-9);
    EXPECT_EQ(fit.samples, 701);
    // The start (eq. 3 on the samples) is only close; the fit moved away from it.
    EXPECT_NEAR(fit.start.zeta / truth.zeta, 1.0, 0.05);
  }
}

TEST(Identify, FitRecoversASimulatedDelayedLoop) {
  const double zeta = 0.2, w_n = 8.0, delay = 0.2, t_step = 0.1;
  SimOptions o = run_options(4, 1e-3, 1e-11, 1e-13);
  o.log = {"y.y"};
  const Result r = simulate(delayed_loop(zeta, w_n, delay, t_step, 0.0, 2.0), o);
  const SecondOrderFit fit = fit_second_order(r.t, r.column("y.y"), 2.0, t_step, true);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.model.zeta / zeta, 1.0, 1e-6);
  EXPECT_NEAR(fit.model.w_n / w_n, 1.0, 1e-6);
  EXPECT_NEAR(fit.model.t_d / delay, 1.0, 1e-6);
  EXPECT_LT(fit.rms, 1e-7);
}

TEST(Identify, FitParamErrors) {
  const std::vector<double> t = {0, 1, 2, 3, 4}, y = {0, 0.5, 0.9, 0.99, 1.0};
  EXPECT_THROW_MSG(fit_second_order(t, {0, 1}, 1.0, 0.0, false), ParamError, "\"y\"",
                   "as many samples as t (5), got 2");
  EXPECT_THROW_MSG(fit_second_order(t, y, 1.0, 2.5, false), ParamError, "\"t\"",
                   "at least 4 samples at or after t_step = 2.5, got 2");
  EXPECT_THROW_MSG(fit_second_order(t, y, 1.0, 0.0, false), ParamError,
                   "does not overshoot final = 1");
  EXPECT_THROW_MSG(fit_second_order(t, y, 0.0, 0.0, false), ParamError, "\"final\"",
                   "must differ from initial = 0");
}

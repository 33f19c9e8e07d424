// DelayRobustSMC: nominal values and the reduction to eq. (12) for a degenerate interval, the
// reaching condition S S' <= -eta |S| checked on plants across the whole uncertainty box (the
// bound 19-21 is valid), the cascade with a perfect zero-delay predictor and with a transport
// delay plus OutputPredictor (no overshoot), the ideal sign, and parameter errors.
#include "blocksim/blocks/delay_robust_smc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/blocks/sliding_mode_controller.hpp"
#include "blocksim/simulator.hpp"
#include "smc_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using smc_test::kWn;
using smc_test::kZeta;

namespace {

// An uncertainty box around the paper's inner loop (w_n = 188.32, zeta = 0.114449).
DelayRobustSMC::Params box(double boundary = 0.05) {
  DelayRobustSMC::Params p;
  p.w_n1 = 150;
  p.w_n2 = 230;
  p.zeta_1 = 0.08;
  p.zeta_2 = 0.16;
  p.lambda = 100;
  p.eta = 2e4;
  p.boundary = boundary;
  return p;
}

Json to_json(const DelayRobustSMC::Params& p) { return DelayRobustSMC::param_table().to_json(p); }

// Unit step at t = 0 -> DelayRobustSMC -> [TransportDelay td] -> plant; the prediction of
// y(t + td) comes from an exact OutputPredictor, or for td = 0 is the plant's own y, y'.
Diagram cascade(const DelayRobustSMC::Params& p, double td) {
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("DelayRobustSMC", "smc", to_json(p));
  d.add("Constant", "no_v", {{"value", {0.0}}});
  smc_test::add_plant(d);
  d.connect("ref.y", "smc.y_ref");
  d.connect("no_v.y", "uv.u2");
  if (td == 0) {
    d.connect("smc.u", "uv.u1");
    d.connect("y.y", "smc.y_pred");
    d.connect("ydot.y", "smc.yd_pred");
  } else {
    d.add("TransportDelay", "delay", {{"delay", td}});
    d.add("OutputPredictor", "pred", {{"wn", kWn}, {"zeta", kZeta}, {"delay", td}});
    d.connect("smc.u", "delay.u");
    d.connect("delay.y", "uv.u1");
    d.connect("y.y", "pred.y");
    d.connect("ydot.y", "pred.y_dot");
    d.connect("smc.u", "pred.u");
    d.connect("pred.y_pred", "smc.y_pred");
    d.connect("pred.yd_pred", "smc.yd_pred");
  }
  return d;
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

}  // namespace

TEST(DelayRobustSMC, NominalValuesAreGeometricMeans) {
  const DelayRobustSMC smc(box());
  EXPECT_DOUBLE_EQ(smc.nominal_w_n(), std::sqrt(150.0 * 230.0));
  EXPECT_DOUBLE_EQ(smc.nominal_zeta(), std::sqrt(0.08 * 0.16));
}

TEST(DelayRobustSMC, DegenerateIntervalIsEquation12) {
  // w_n1 = w_n2, zeta_1 = zeta_2: F = 0, rho = eta / w_n^2 and u is eq. (12). Relative 1e-13.
  DelayRobustSMC::Params p;
  p.w_n1 = p.w_n2 = 10;
  p.zeta_1 = p.zeta_2 = 0.3;
  p.lambda = 5;
  p.eta = 20;
  p.boundary = 2;
  SlidingModeController::Params q;
  q.w_n = 10;
  q.zeta = 0.3;
  q.lambda = 5;
  q.rho = 20.0 / 100.0;
  q.boundary = 2;
  const DelayRobustSMC robust(p);
  const SlidingModeController smc(q);
  for (const std::vector<double>& in : {std::vector<double>{0.7, 0.2, -1.5, 0.4, 3.0},
                                        std::vector<double>{1.0, 0.99, 0.1, 0.0, 0.0},
                                        std::vector<double>{-2.0, 1.0, 30.0, -4.0, 7.0}}) {
    smc_test::Probe a(robust, in), b(smc, in);
    EXPECT_NEAR(a.output("rho"), 0.2, 1e-15);
    EXPECT_NEAR(a.output("S"), b.output("S"), 1e-13);
    EXPECT_NEAR(a.output("e"), b.output("e"), 1e-15);
    EXPECT_NEAR(a.output("u"), b.output("u"), 1e-13 * std::max(1.0, std::fabs(b.output("u"))));
  }
}

TEST(DelayRobustSMC, ReachingConditionHoldsOverTheWholeUncertaintyBox) {
  // For plants y'' = -2 zeta w_n y' - w_n^2 y + w_n^2 u with (w_n, zeta) anywhere in the box and
  // states/references on a grid, the block's u gives S' = y_ref'' - y'' + lambda e' with
  // S S' <= -eta |S| wherever |S| >= boundary (there sat = sign). Relative tolerance 1e-9.
  const auto p = box();
  const DelayRobustSMC smc(p);
  int checked = 0;
  double tightest = kInfinity;  // smallest margin (-S S' / |S|) / eta found
  for (double y : {-2.0, 0.0, 0.3, 1.5})
    for (double yd : {-40.0, 0.0, 25.0})
      for (double yr : {0.0, 1.0})
        for (double yr_d : {0.0, 3.0})
          for (double yr_dd : {0.0, -50.0}) {
            smc_test::Probe probe(smc, {yr, y, yd, yr_d, yr_dd});
            const double s = probe.output("S"), u = probe.output("u");
            if (std::fabs(s) < p.boundary) continue;
            for (double wn : {150.0, 170.0, std::sqrt(150.0 * 230.0), 210.0, 230.0})
              for (double zeta : {0.08, 0.1, std::sqrt(0.08 * 0.16), 0.16}) {
                const double y_ddot = -2 * zeta * wn * yd - wn * wn * y + wn * wn * u;
                const double s_dot = yr_dd - y_ddot + p.lambda * (yr_d - yd);
                const double margin = -s * s_dot / std::fabs(s) / p.eta;
                EXPECT_GE(margin, 1.0 - 1e-9)
                    << "w_n " << wn << " zeta " << zeta << " y " << y << " y' " << yd;
                tightest = std::min(tightest, margin);
                ++checked;
              }
          }
  EXPECT_GT(checked, 1000);
  EXPECT_LT(tightest, 1.5);  // and the bound is not wildly conservative on this grid
}

TEST(DelayRobustSMC, PerfectPredictorWithoutDelayTracksWithoutOvershoot) {
  // The true plant (188.32, 0.114449) is inside the box but not at its nominal point
  // (185.7, 0.113). No overshoot (< 0.1 %), S in the layer once reached, |e| <= boundary / lambda.
  const auto p = box();
  const Result r = simulate(cascade(p, 0.0), tight_options(0.2, 1e-4));
  const auto y = r.column("y.y"), s = r.column("smc.S"), e = r.column("smc.e");
  EXPECT_LT(max_of(y), 1.001);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] >= 0.01) {
      EXPECT_LE(std::fabs(s[i]), p.boundary * (1 + 1e-6)) << "t = " << r.t[i];
    }
    if (r.t[i] >= 0.15) {
      EXPECT_LE(std::fabs(e[i]), p.boundary / p.lambda) << "t = " << r.t[i];
    }
  }
  EXPECT_GT(y.back(), 1 - p.boundary / p.lambda);
  EXPECT_GT(r.column("smc.rho")[0], 0.0);
}

TEST(DelayRobustSMC, TransportDelayWithOutputPredictorTracksWithoutOvershoot) {
  // Input delay td = 20 ms (about 4 periods of the inner loop's oscillation) with an exact
  // Smith predictor: the plant output is the predicted one td later, and does not overshoot.
  // (The match is ~1e-4, not solver accuracy: the TransportDelay's history smooths the kink of u
  // at the boundary-layer corner, which excites the lightly damped plant a little.)
  const double td = 0.02;
  const Result r = simulate(cascade(box(), td), tight_options(0.3, 1e-4));
  const auto y = r.column("y.y");
  EXPECT_LT(max_of(y), 1.001);
  EXPECT_GT(y.back(), 0.999);
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= td) {
      EXPECT_NEAR(r.at("pred.y_pred", r.t[i] - td), y[i], 1e-3) << "t = " << r.t[i];
    }
}

TEST(DelayRobustSMC, IdealSignEndsInTheChatteringGuard) {
  try {
    simulate(cascade(box(0.0), 0.0), tight_options(0.1, 1e-4));
    FAIL() << "expected the chattering guard";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("chattering"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("smc: zero crossing \"sign\""), std::string::npos)
        << e.what();
  }
}

TEST(DelayRobustSMC, ParameterErrors) {
  Diagram d;
  const Json ok = to_json(box());
  auto with = [&](const char* key, const Json& v) {
    Json j = ok;
    j[key] = v;
    return j;
  };
  auto without = [&](const char* key) {
    Json j = ok;
    j.erase(key);
    return j;
  };
  EXPECT_NO_THROW(d.add("DelayRobustSMC", "good", ok));
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("w_n2", 100.0)), ParamError,
                   "block \"c\" (type DelayRobustSMC)",
                   "parameter \"w_n2\": must be >= w_n1 = 150, got 100",
                   "[w_n1, w_n2] is the interval of the natural frequency");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("zeta_2", 0.05)), ParamError,
                   "parameter \"zeta_2\": must be >= zeta_1 = 0.08, got 0.05",
                   "[zeta_1, zeta_2] is the interval of the damping ratio");
  for (const char* key : {"w_n1", "w_n2", "zeta_1", "zeta_2", "lambda"})
    EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", without(key)), ParamError,
                     std::string("parameter \"") + key + "\": missing required parameter");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("w_n1", 0.0)), ParamError,
                   "parameter \"w_n1\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("w_n2", -1.0)), ParamError,
                   "parameter \"w_n2\": must be > 0, got -1");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("zeta_1", -0.1)), ParamError,
                   "parameter \"zeta_1\": must be >= 0, got -0.1");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("zeta_2", -0.1)), ParamError,
                   "parameter \"zeta_2\": must be >= 0, got -0.1");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("lambda", 0.0)), ParamError,
                   "parameter \"lambda\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("eta", 0.0)), ParamError,
                   "parameter \"eta\": must be > 0, got 0");
  EXPECT_THROW_MSG(d.add("DelayRobustSMC", "c", with("boundary", -1.0)), ParamError,
                   "parameter \"boundary\": must be >= 0, got -1");
}

// Control-design tools (core/include/blocksim/control_design.hpp):
// - eq. (3) inverts the closed-form overshoot and peak time (1e-12), and gives the paper's
//   E1 model from its measured overshoot and peak time;
// - the least-squares fit recovers (zeta, w_n, t_d) from synthetic closed-form samples (1e-6)
//   and from a simulated second-order loop with a 0.2 s TransportDelay (1e-6);
// - design_smc: the equations, the parameter names of SlidingModeController, and on the exact
//   inner-loop model the cascade settles (2 %) within t_s plus the reaching time, without
//   overshoot;
// - design_delay_robust_smc: geometric means (17), intervals from models, names of DelayRobustSMC;
// - measure_step against the sampled response of diagrams/mass_spring_damper_pid.json;
// - deovershoot on that diagram: overshoot below 0.5 % and a 2 % settling time no longer than the
//   PID's, checked on the returned diagram independently of StepInfo; it loads from a file;
// - parameter errors, matched by message.
#include "blocksim/control_design.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "blocksim/diagram_file.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const std::string kMsd = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/mass_spring_damper_pid.json";

double overshoot_of(double zeta) { return std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)); }
double peak_time_of(double zeta, double w_n) { return M_PI / (w_n * std::sqrt(1 - zeta * zeta)); }

std::set<std::string> param_names(const std::string& type) {
  std::set<std::string> out;
  for (const auto& s : default_registry().get(type).params) out.insert(s.name);
  return out;
}

std::set<std::string> keys(const Json& j) {
  std::set<std::string> out;
  for (auto it = j.begin(); it != j.end(); ++it) out.insert(it.key());
  return out;
}

// Step (time t_step, initial -> final) -> TransportDelay -> y'' = w_n^2 (u - y) - 2 zeta w_n y';
// without `connect_ref` the delay's input is left for the caller.
Diagram delayed_loop(double zeta, double w_n, double delay, double t_step, double initial,
                     double final, bool connect_ref = true) {
  Diagram d;
  d.add("Step", "ref", {{"time", t_step}, {"initial", initial}, {"final", final}});
  d.add("TransportDelay", "delay", {{"delay", delay}, {"initial", initial}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.add("Gain", "wn2", {{"k", w_n * w_n}});
  d.add("Gain", "damp", {{"k", 2 * zeta * w_n}});
  d.add("Sum", "acc", {{"signs", "+-"}});
  d.add("Integrator", "ydot");
  d.add("Integrator", "y", {{"x0", {initial}}});
  if (connect_ref) d.connect("ref.y", "delay.u");
  d.connect("delay.y", "err.u1");
  d.connect("y.y", "err.u2");
  d.connect("err.y", "wn2.u");
  d.connect("wn2.y", "acc.u1");
  d.connect("ydot.y", "damp.u");
  d.connect("damp.y", "acc.u2");
  d.connect("acc.y", "ydot.u");
  d.connect("ydot.y", "y.u");
  return d;
}

// The sampled 2 % settling time: the last sample outside the band (an independent check).
double sampled_settling(const std::vector<double>& t, const std::vector<double>& y, double final,
                        double size, double t_step) {
  double last = t_step;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t_step && std::fabs(y[i] - final) > 0.02 * size) last = t[i];
  return last - t_step;
}

}  // namespace

// --- eq. (3) ---

TEST(ControlDesign, IdentifyInvertsTheClosedForm) {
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

TEST(ControlDesign, IdentifyParamErrors) {
  EXPECT_THROW_MSG(identify_from_overshoot(0.0, 1.0), ParamError, "\"overshoot\"",
                   "must be in (0, 1)", "got 0");
  EXPECT_THROW_MSG(identify_from_overshoot(1.2, 1.0), ParamError, "\"overshoot\"", "got 1.2");
  EXPECT_THROW_MSG(identify_from_overshoot(0.2, 0.1, 0.1), ParamError, "\"t_peak\"",
                   "must be greater than dead_time = 0.1, got 0.1");
  EXPECT_THROW_MSG(identify_from_overshoot(0.2, 1.0, -0.1), ParamError, "\"dead_time\"",
                   "must be >= 0");
}

// --- least squares ---

TEST(ControlDesign, FitRecoversSyntheticParameters) {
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

TEST(ControlDesign, FitRecoversASimulatedDelayedLoop) {
  const double zeta = 0.2, w_n = 8.0, delay = 0.2, t_step = 0.1;
  SimOptions o;
  o.t_end = 4;
  o.output_step = 1e-3;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.log = {"y.y"};
  const Result r = simulate(delayed_loop(zeta, w_n, delay, t_step, 0.0, 2.0), o);
  const SecondOrderFit fit = fit_second_order(r.t, r.column("y.y"), 2.0, t_step, true);
  EXPECT_TRUE(fit.converged);
  EXPECT_NEAR(fit.model.zeta / zeta, 1.0, 1e-6);
  EXPECT_NEAR(fit.model.w_n / w_n, 1.0, 1e-6);
  EXPECT_NEAR(fit.model.t_d / delay, 1.0, 1e-6);
  EXPECT_LT(fit.rms, 1e-7);
}

TEST(ControlDesign, FitParamErrors) {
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

// --- SMC designs ---

TEST(ControlDesign, DesignSmcEquationsAndNames) {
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

TEST(ControlDesign, DesignedSmcSettlesInTheTargetTimeOnTheModel) {
  // The SMC designed for t_s = 50 ms on the exact inner-loop model: the sliding dynamics
  // e' = -lambda e reach the 2 % band at t_s after the reaching phase, which lasts at most
  // (lambda - boundary) / (w_n^2 (rho - 0)) for a unit step (S(0) = lambda), here 0.5 ms.
  const double zeta = 0.114449, w_n = 188.32, t_s = 0.05;
  const SmcDesign d = design_smc({zeta, w_n, 0}, t_s, 1.0, 0.05);
  // ref -> smc -> plant (the TransportDelay with delay 0 passes its input through).
  Diagram c = delayed_loop(zeta, w_n, 0.0, 0.0, 0.0, 1.0, false);
  c.add("SlidingModeController", "smc", d.params);
  c.add("StepInfo", "si", {{"final", 1.0}});
  c.connect("ref.y", "smc.y_ref");
  c.connect("y.y", "smc.y");
  c.connect("ydot.y", "smc.y_dot");
  c.connect("smc.u", "delay.u");
  c.connect("y.y", "si.u");
  c.connect("ydot.y", "si.u_dot");
  SimOptions o;
  o.t_end = 0.2;
  o.output_step = 1e-3;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const Result r = simulate(c, o);
  const double t_reach = d.lambda / (w_n * w_n * d.rho);
  EXPECT_LT(r.column("si.overshoot").back(), 1e-9);
  EXPECT_GT(r.column("si.settling_2").back(), t_s);
  EXPECT_LT(r.column("si.settling_2").back(), t_s + t_reach);
}

TEST(ControlDesign, DesignSmcParamErrors) {
  const SecondOrderModel m{0.1, 10, 0};
  EXPECT_THROW_MSG(design_smc(m, 0.0, 1, 0.1), ParamError, "\"settling_time\"", "must be > 0");
  EXPECT_THROW_MSG(design_smc(m, 1.0, -1, 0.1), ParamError, "\"disturbance_bound\"",
                   "must be >= 0");
  EXPECT_THROW_MSG(design_smc(m, 1.0, 1, -0.1), ParamError, "\"boundary\"", "must be >= 0");
  EXPECT_THROW_MSG(design_smc({0.1, 0.0, 0}, 1.0, 1, 0.1), ParamError, "\"w_n\"", "must be > 0");
  EXPECT_THROW_MSG(design_smc({-0.1, 10, 0}, 1.0, 1, 0.1), ParamError, "\"zeta\"", "must be >= 0");
}

TEST(ControlDesign, DelayRobustDesign) {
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

// --- measured metrics and deovershoot on a diagram that is not from the paper ---

TEST(ControlDesign, MeasureStepOnTheMassSpringDamper) {
  const DiagramFile f = load_diagram_file(kMsd);
  StepSpec spec;
  spec.final_value = 0.1;
  spec.t_step = 0.5;
  Result r;
  const StepMetrics m = measure_step(f, "plant.y", spec, &r);
  // Against the 10 ms output grid of the same run (the grid can only miss the true extremes).
  const auto y = r.column("plant.y");
  const double y_max = *std::max_element(y.begin(), y.end());
  EXPECT_GE(m.peak, y_max - 1e-12);
  EXPECT_NEAR(m.overshoot, (y_max - 0.1) / 0.1, 1e-3);
  EXPECT_NEAR(m.settling_2, sampled_settling(r.t, y, 0.1, 0.1, 0.5), 0.011);
  EXPECT_TRUE(m.settled_2);
  EXPECT_GT(m.overshoot, 0.1);  // it overshoots: the example for deovershoot
  EXPECT_THROW_MSG(measure_step(f, "plant.q", spec), DiagramError, "plant");
}

TEST(ControlDesign, DeovershootMassSpringDamper) {
  const DiagramFile f = load_diagram_file(kMsd);
  DeovershootReport rep;
  const Json doc = deovershoot(f, "ref", "plant.y", {}, &rep);

  // The report: before (the PID alone) overshoots, after does not and is no slower.
  EXPECT_GT(rep.before.overshoot, 0.1);
  EXPECT_LT(rep.after.overshoot, 0.005);
  EXPECT_LE(rep.after.settling_2, rep.before.settling_2);
  EXPECT_TRUE(rep.after.settled_2);
  EXPECT_EQ(rep.loop_input, "pid.r");
  EXPECT_EQ(rep.smc_block, "smc");
  const SecondOrderModel eq3 = identify_from_overshoot(rep.before.overshoot, rep.before.t_peak);
  EXPECT_DOUBLE_EQ(rep.model.w_n, eq3.w_n);
  EXPECT_DOUBLE_EQ(rep.design.lambda, std::log(50.0) / (0.8 * rep.before.settling_2));
  ASSERT_TRUE(rep.fit.has_value());
  EXPECT_TRUE(rep.fit->converged);

  // The new diagram: ref -> smc -> pid.r, plant.y -> smc.y.
  std::set<std::pair<std::string, std::string>> conns;
  for (const auto& c : doc["connections"])
    conns.insert({c[0].get<std::string>(), c[1].get<std::string>()});
  EXPECT_TRUE(conns.count({"ref.y", "smc.y_ref"}));
  EXPECT_TRUE(conns.count({"smc.u", "pid.r"}));
  EXPECT_TRUE(conns.count({"plant.y", "smc.y"}));
  EXPECT_FALSE(conns.count({"ref.y", "pid.r"}));

  // Independently of StepInfo: written to a file, loaded as `blocksim validate` does, and
  // simulated on a 1 ms grid.
  const std::string path = testing::TempDir() + "/deovershoot_msd.json";
  {
    std::ofstream out(path);
    out << doc.dump(2) << "\n";
  }
  DiagramFile g = load_diagram_file(path);
  std::remove(path.c_str());
  g.options.output_step = 1e-3;
  const Result r = simulate(g.diagram, g.options);
  const auto y = r.column("plant.y");
  const double y_max = *std::max_element(y.begin(), y.end());
  EXPECT_LT((y_max - 0.1) / 0.1, 0.005);
  Result pid_run;
  DiagramFile f1 = f;
  f1.options.output_step = 1e-3;
  pid_run = simulate(f1.diagram, f1.options);
  EXPECT_LE(sampled_settling(r.t, y, 0.1, 0.1, 0.5),
            sampled_settling(pid_run.t, pid_run.column("plant.y"), 0.1, 0.1, 0.5));
}

TEST(ControlDesign, DeovershootErrors) {
  const DiagramFile f = load_diagram_file(kMsd);
  EXPECT_THROW_MSG(deovershoot(f, "pid", "plant.y"), ParamError, "\"reference\"",
                   "block \"pid\" is a PID, not a Step");
  EXPECT_THROW_MSG(deovershoot(f, "nope", "plant.y"), DiagramError, "nope");
  EXPECT_THROW_MSG(deovershoot(f, "ref", "plant.q"), DiagramError, "plant");
  DeovershootOptions o;
  o.loop_input = "pid.y";
  EXPECT_THROW_MSG(deovershoot(f, "ref", "plant.y", o), ParamError, "\"loop_input\"",
                   "\"pid.y\" is not driven by \"ref.y\"", "it drives: pid.r");
  o = {};
  o.settling_ratio = 0;
  EXPECT_THROW_MSG(deovershoot(f, "ref", "plant.y", o), ParamError, "\"settling_ratio\"");

  // A loop that does not overshoot: nothing to remove.
  const Json lag = {{"version", 1},
                    {"blocks",
                     {{{"name", "ref"}, {"type", "Step"}, {"params", {{"time", 0.0}}}},
                      {{"name", "lag"},
                       {"type", "TransferFunction"},
                       {"params", {{"num", {1}}, {"den", {0.1, 1}}}}}}},
                    {"connections", Json::array({Json::array({"ref.y", "lag.u"})})},
                    {"simulation", {{"t_end", 1.0}}}};
  EXPECT_THROW_MSG(deovershoot(load_diagram_json(lag, "<lag>"), "ref", "lag.y"), ParamError,
                   "\"output\"", "does not overshoot 1");
}

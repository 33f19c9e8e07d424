// Step metrics (design/include/blocksim/design/step_metrics.hpp):
// - measure_step against the sampled response of diagrams/mass_spring_damper_pid.json;
// - without a derivative, peaks (and undershoots) refined on the dense output agree with the
//   closed form and with the derivative-located ones (1e-8 at rtol 1e-10), and on the paper's
//   E1 loop give the acceptance figures t_p = 0.0167937 s, w_n = 188.307 rad/s;
// - a diagram with a C++ plugin block is measured as any other.
#include "blocksim/design/step_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "blocksim/design/second_order.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/simulator.hpp"
#include "design/design_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace blocksim::design_test;

TEST(StepMetrics, MeasureStepOnTheMassSpringDamper) {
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

// --- peaks without a derivative: refined on the dense output, exact to solver tolerance ---

namespace {

// Step at t_step -> y'' = w_n^2 (u - y) - 2 zeta w_n y' (delayed_loop with no delay).
DiagramFile second_order_file(double zeta, double w_n, double t_step, double t_end) {
  DiagramFile f;
  f.diagram = delayed_loop(zeta, w_n, 0.0, t_step, 0.0, 1.0);
  f.options = run_options(t_end, t_end / 100, 1e-10, 1e-12);
  return f;
}

}  // namespace

TEST(StepMetrics, PeakWithoutDerivativeMatchesTheClosedForm) {
  // t_p = pi / w_d and M_p = exp(-zeta pi / sqrt(1 - zeta^2)) exactly; without a derivative the
  // accepted-step peak alone is off by |u''| h^2 / 8 (1e-4 relative in t_p in the tests).
  for (double zeta : {0.05, 0.114449, 0.3, 0.6}) {
    SCOPED_TRACE(zeta);
    const double w_n = 188.32, t_step = 0.01;
    const DiagramFile f =
        second_order_file(zeta, w_n, t_step, t_step + 4 * peak_time_of(zeta, w_n));
    StepSpec spec;
    spec.t_step = t_step;
    const StepMetrics sampled = measure_step(f, "y.y", spec);
    spec.derivative = "ydot.y";
    const StepMetrics exact = measure_step(f, "y.y", spec);
    EXPECT_EQ(sampled.runs, 2);
    EXPECT_EQ(exact.runs, 1);
    EXPECT_NEAR(sampled.t_peak / peak_time_of(zeta, w_n), 1.0, 1e-8);
    EXPECT_NEAR(sampled.overshoot / overshoot_of(zeta), 1.0, 1e-8);
    EXPECT_NEAR(exact.t_peak / peak_time_of(zeta, w_n), 1.0, 1e-8);
    EXPECT_NEAR(sampled.t_peak / exact.t_peak, 1.0, 1e-8);
    // Rise and settling times are root-found either way (the slope's zero crossing changes the
    // steps a little).
    EXPECT_NEAR(sampled.rise_time / exact.rise_time, 1.0, 1e-8);
    EXPECT_NEAR(sampled.settling_2 / exact.settling_2, 1.0, 1e-8);
  }
}

TEST(StepMetrics, UndershootWithoutDerivativeIsRefinedToo) {
  // A non-minimum-phase response: (1 - s/z) w_n^2 / (s^2 + 2 zeta w_n s + w_n^2) dips first.
  const double zeta = 0.5, w_n = 10, z = 5;
  DiagramFile f;
  f.diagram.add("Step", "ref", {{"time", 0.1}});
  f.diagram.add("TransferFunction", "g",
                {{"num", {-w_n * w_n / z, w_n * w_n}},
                 {"den", {1.0, 2 * zeta * w_n, w_n * w_n}},
                 {"output_derivative", true}});
  f.diagram.connect("ref.y", "g.u");
  f.options = run_options(3, 0.1, 1e-10, 1e-12);
  StepSpec spec;
  spec.t_step = 0.1;
  const StepMetrics sampled = measure_step(f, "g.y", spec);
  spec.derivative = "g.dy";
  const StepMetrics exact = measure_step(f, "g.y", spec);
  ASSERT_GT(exact.undershoot, 0.1);
  EXPECT_NEAR(sampled.undershoot / exact.undershoot, 1.0, 1e-8);
  EXPECT_NEAR(sampled.overshoot / exact.overshoot, 1.0, 1e-8);
  EXPECT_NEAR(sampled.t_peak / exact.t_peak, 1.0, 1e-7);
}

TEST(StepMetrics, PaperE1WithoutDerivative) {
  // The acceptance figures of issue 11 (item 8): on the paper's E1 loop at its own settings
  // (rtol 1e-8), without a derivative, t_p = 0.0167937 s and w_n = 188.307 rad/s; with and
  // without the derivative the peak times agree to ~1e-7 (each within solver tolerance of the
  // tight-tolerance value 0.01679367520).
  const DiagramFile f =
      load_diagram_file(std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/paper/e1_pid.json");
  StepSpec spec;
  const StepMetrics m = measure_step(f, "motor.y", spec);
  spec.derivative = "motor.dy";
  const StepMetrics d = measure_step(f, "motor.y", spec);
  EXPECT_NEAR(m.t_peak, 0.0167937, 5e-8);
  EXPECT_NEAR(m.t_peak / d.t_peak, 1.0, 2e-7);
  EXPECT_NEAR(m.t_peak / 0.01679367520, 1.0, 1e-7);
  EXPECT_NEAR(m.overshoot / d.overshoot, 1.0, 1e-9);
  const SecondOrderModel e1 = identify_from_overshoot(m.overshoot, m.t_peak);
  EXPECT_NEAR(e1.w_n, 188.307, 5e-4);
  EXPECT_NEAR(e1.zeta, 0.114449, 5e-7);
  // The identify tool gives the same.
  const Identification id = identify(f.diagram, f.options, "motor.y", StepSpec{});
  EXPECT_EQ(id.eq3.w_n, e1.w_n);
  EXPECT_TRUE(id.fit.converged);
}

TEST(StepMetrics, APluginBlockInTheLoop) {
  // The loop's gain is the test plugin's TestDoubler (y = 2 u): the diagram cannot be rebuilt
  // from the registry of built-in blocks alone, and the measurement works on it as on any.
  load_plugin(TEST_GOOD_PLUGIN);
  const double zeta = 0.2, w_n = 5;
  DiagramFile f;
  f.diagram.add("Step", "ref", {{"time", 0.0}});
  f.diagram.add("TestDoubler", "dbl");
  f.diagram.add("TransferFunction", "g",
                {{"num", {0.5 * w_n * w_n}}, {"den", {1.0, 2 * zeta * w_n, w_n * w_n}}});
  f.diagram.connect("ref.y", "dbl.u");
  f.diagram.connect("dbl.y", "g.u");
  f.options = run_options(5, 0, 1e-10, 1e-12);
  const StepMetrics m = measure_step(f, "g.y", StepSpec{});
  EXPECT_NEAR(m.t_peak / peak_time_of(zeta, w_n), 1.0, 1e-8);
  EXPECT_NEAR(m.overshoot / overshoot_of(zeta), 1.0, 1e-8);
  EXPECT_FALSE(f.diagram.has_block("stepinfo"));  // a copy was measured
}

// Analytic partials of the built-in blocks: for each block a small diagram that exercises it
// (with its mode branches: limits active and inactive, clamps, '/' ops, matrix gains, MIMO
// systems), the Jacobian the solver assembles from the blocks' partials against central
// differences of the whole right-hand side, with no block differentiated numerically. Then every
// registered block type: it gives its partials or depends on nothing.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/jacobian.hpp"
#include "blocksim/model.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/simulator.hpp"
#include "buildable_params.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// Tolerance of expect_matches (relative to the row's largest entry): central differences with
// the engine's step are good to about 1e-7 on these smooth branches.
constexpr double kTol = 1e-5;

// Runs d to each time in `times`, checks the assembled Jacobian against central differences
// and that no block was differentiated numerically. Returns the number of states.
int check_partials(const Diagram& d, const std::vector<double>& times, const std::string& what,
                   double max_step = 0.02) {
  const Model m(d);
  SimOptions o;
  o.rtol = 1e-9;
  o.atol = 1e-11;
  o.max_step = max_step;
  for (double t : times) {
    const JacobianAt J = jacobian_at(m, run_until(o, t));
    const std::string where = what + " at t = " + std::to_string(t);
    EXPECT_EQ(J.numeric_blocks, 0) << where;
    expect_matches(J, kTol, where);
  }
  return m.num_states();
}

// x' = sine(t) - gain * block(x): a scalar state through one block with input u and output y.
Diagram loop_through(const std::string& type, const Json& params, double x0, double gain = 1.0,
                     const std::string& in = "u", const std::string& out = "y") {
  Diagram d;
  d.add("Sine", "src", {{"amplitude", 0.5}, {"frequency", 1.3}});
  d.add("Integrator", "x", {{"x0", {x0}}});
  d.add(type, "b", params);
  d.add("Gain", "g", {{"k", -gain}});
  d.add("Sum", "s", {{"signs", "++"}});
  d.connect("x.y", "b." + in);
  d.connect("b." + out, "g.u");
  d.connect("src.y", "s.u1");
  d.connect("g.y", "s.u2");
  d.connect("s.y", "x.u");
  return d;
}

}  // namespace

TEST(Partials, ScalarAndMatrixGainSumAndProductWithDivision) {
  Diagram d;
  d.add("Integrator", "x", {{"x0", {1.0, 2.0}}});
  d.add("Gain", "K", {{"k", {{-1.0, 0.0}, {2.0, -3.0}}}});  // a zero entry: not declared
  d.add("Gain", "k", {{"k", 0.5}, {"width", 2}});
  d.add("Integrator", "z", {{"x0", {1.5}}});
  d.add("Product", "p", {{"ops", "*/"}});  // y = x0 / z
  d.add("Product", "q", {{"ops", "/**"}, {"width", 2}});
  d.add("Sum", "s", {{"signs", "+-"}});
  d.add("Sum", "s2", {{"signs", "+-+"}, {"width", 2}});
  d.add("Constant", "c", {{"value", {1.0, -1.0}}});
  d.add("Demux", "dm", {{"widths", {1.0, 1.0}}});
  d.connect("x.y", "K.u");
  d.connect("K.y", "k.u");
  d.connect("x.y", "dm.u");
  d.connect("dm.y1", "p.u1");
  d.connect("z.y", "p.u2");
  d.connect("p.y", "s.u1");
  d.connect("dm.y2", "s.u2");
  d.connect("s.y", "z.u");
  d.connect("c.y", "q.u1");  // y = x * K x / c
  d.connect("x.y", "q.u2");
  d.connect("K.y", "q.u3");
  d.connect("k.y", "s2.u1");
  d.connect("q.y", "s2.u2");
  d.connect("c.y", "s2.u3");
  d.connect("s2.y", "x.u");
  EXPECT_EQ(check_partials(d, {0.1, 0.4}, "gain/sum/product"), 3);
}

TEST(Partials, IntegratorFreeAndHeldAtEitherLimitWithReset) {
  Diagram d;
  d.add("Constant", "one", {{"value", {1.0}}});
  d.add("Integrator", "t", {{"x0", {0.0}}});  // t
  d.add("Gain", "G", {{"k", {{1.0}, {-1.0}}}});
  d.add("Gain", "f", {{"k", 0.1}, {"width", 2}});
  d.add("Sum", "s", {{"signs", "++"}, {"width", 2}});
  d.add("Step", "r", {{"time", 50.0}});
  d.add("Integrator", "x",
        {{"x0", {0.0, 0.0}}, {"lower", -0.3}, {"upper", 0.5}, {"reset", "rising"}});
  d.connect("one.y", "t.u");
  d.connect("t.y", "G.u");
  d.connect("x.y", "f.u");
  d.connect("G.y", "s.u1");
  d.connect("f.y", "s.u2");
  d.connect("s.y", "x.u");
  d.connect("r.y", "x.reset");
  // t = 0.5: both free; t = 2: x0 held at upper, x1 at lower (derivatives 0, also d/dx).
  check_partials(d, {0.5, 2.0}, "limited integrator");
}

TEST(Partials, SaturationDeadZoneAbsSignInsideAndOutside) {
  // x from 2 falls through the limits: saturated at t = 0.5, inside at t = 2.5.
  check_partials(loop_through("Saturation", {{"lower", -1.0}, {"upper", 1.0}}, 2.0), {0.5, 2.5},
                 "saturation");
  check_partials(loop_through("Saturation", {{"lower", -kInfinity}, {"upper", 1.0}}, 2.0),
                 {0.5, 2.5}, "one-sided saturation");
  check_partials(loop_through("DeadZone", {{"start", -0.5}, {"end", 0.5}}, 2.0, 1.5), {0.5},
                 "dead zone above");
  check_partials(loop_through("DeadZone", {{"start", -0.5}, {"end", 0.5}}, 0.2, 1.5), {0.3},
                 "dead zone inside");
  check_partials(loop_through("Abs", {}, 1.0), {0.5, 2.0}, "abs");
  check_partials(loop_through("Abs", {}, -1.0, -0.5), {0.3}, "abs below 0");
  check_partials(loop_through("Sign", {}, 2.0, 0.3), {0.5, 1.5}, "sign");
  check_partials(loop_through("CoulombViscousFriction", {{"coulomb", 0.2}, {"viscous", 0.7}}, 2.0),
                 {0.5, 1.5}, "coulomb and viscous friction");
}

namespace {

// x' = sin t - b(control; x, -2 x) for a switch b with data ports `first`, `second` and its
// control on port `control` fed by sin t + bias.
Diagram switching_loop(const std::string& type, const std::string& first,
                       const std::string& control, const std::string& second, double bias) {
  Diagram d;
  d.add("Sine", "src");
  d.add("Sine", "c", {{"bias", bias}});
  d.add("Integrator", "x", {{"x0", {1.0}}});
  d.add("Gain", "g2", {{"k", -2.0}});
  d.add(type, "b");
  d.add("Sum", "s", {{"signs", "+-"}});
  d.connect("c.y", "b." + control);
  d.connect("x.y", "b." + first);
  d.connect("x.y", "g2.u");
  d.connect("g2.y", "b." + second);
  d.connect("src.y", "s.u1");
  d.connect("b.y", "s.u2");
  d.connect("s.y", "x.u");
  return d;
}

}  // namespace

TEST(Partials, SwitchesTakeTheBranchOfTheirMode) {
  // Switch: y = x while sin t >= 0 (t = 0.5), -2 x after pi (t = 4).
  check_partials(switching_loop("Switch", "u1", "u2", "u3", 0.0), {0.5, 4.0}, "switch");
  // MultiportSwitch on 1.5 + sin t: port 2 (-2 x) at t = 0.5, port 1 (x) at t = 4.
  check_partials(switching_loop("MultiportSwitch", "u1", "control", "u2", 1.5), {0.5, 4.0},
                 "multiport switch");
}

TEST(Partials, MinMaxTakesTheSelectedInput) {
  // x' = sin(1.3 t) / 2 - min(x, 2) from x = 3: the constant selected at t = 0.3, x at t = 3.
  Diagram d;
  d.add("Sine", "src", {{"amplitude", 0.5}, {"frequency", 1.3}});
  d.add("Integrator", "x", {{"x0", {3.0}}});
  d.add("Constant", "two", {{"value", {2.0}}});
  d.add("Mux", "mx", {{"widths", {1.0, 1.0}}});
  d.add("MinMax", "mm", {{"width", 2}});
  d.add("Sum", "s", {{"signs", "+-"}});
  d.connect("x.y", "mx.u1");
  d.connect("two.y", "mx.u2");
  d.connect("mx.y", "mm.u");
  d.connect("src.y", "s.u1");
  d.connect("mm.y", "s.u2");
  d.connect("s.y", "x.u");
  check_partials(d, {0.3, 3.0}, "min over elements");
}

TEST(Partials, TransferFunctionsAndMimoStateSpace) {
  Diagram d;
  d.add("Sine", "src", {{"frequency", 2.0}});
  d.add("StateSpace", "ss",
        {{"A", {{-1.0, 0.0, 2.0}, {0.0, -2.0, 0.0}, {1.0, 0.0, -3.0}}},
         {"B", {{1.0, 0.0}, {0.0, 1.0}, {0.0, 0.0}}},
         {"C", {{1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}}},
         {"D", {{0.0, 0.5}, {0.0, 0.0}}},
         {"x0", {1.0, -1.0, 0.5}}});
  d.add("TransferFunction", "tf",
        {{"num", {1.0}}, {"den", {1.0, 0.8, 4.0}}, {"output_derivative", true}});
  d.add("TransferFunction", "lead", {{"num", {2.0, 1.0}}, {"den", {0.1, 1.0}}});  // biproper
  d.add("TransferFunction", "motor", {{"num", {2e-11}}, {"den", {1e-12, 3e-11, 1e-10}}});
  d.add("Mux", "mx", {{"widths", {1.0, 1.0}}});
  d.add("Demux", "dm", {{"widths", {1.0, 1.0}}});
  d.add("Sum", "s", {{"signs", "+-"}});
  d.connect("src.y", "mx.u1");
  d.connect("tf.dy", "mx.u2");
  d.connect("mx.y", "ss.u");
  d.connect("ss.y", "dm.u");
  d.connect("dm.y1", "lead.u");
  d.connect("lead.y", "s.u1");
  d.connect("tf.y", "s.u2");
  d.connect("s.y", "tf.u");
  d.connect("dm.y2", "motor.u");
  EXPECT_EQ(check_partials(d, {0.2, 1.0}, "linear systems"), 3 + 2 + 1 + 2);
}

TEST(Partials, PidVariants) {
  const std::vector<Json> variants = {
      {{"kp", 2.0}, {"ki", 1.0}, {"kd", 0.1}, {"b", 0.5}, {"c", 0.2}},
      {{"kp", 2.0}, {"ki", 1.0}, {"kd", 0.1}, {"tf", 0.02}, {"u_min", -0.5}, {"u_max", 0.5}},
      {{"kp", 2.0}, {"ki", 3.0}, {"u_min", -0.4}, {"u_max", 0.4}, {"anti_windup", "clamping"}},
      {{"kp", 2.0},
       {"ki", 3.0},
       {"kd", 0.05},
       {"u_min", -0.4},
       {"u_max", 0.4},
       {"anti_windup", "back_calculation"},
       {"kb", 2.0}},
      {{"kp", 0.0}, {"ki", 1.0}},  // no feedthrough
      {{"kp", 1.5}, {"ki", 1.0}, {"kd", 0.1}, {"u_max", 0.6}, {"input", "error"}},
      {{"kp", 1.5}, {"ki", 1.0}, {"kd", 0.1}, {"sample_time", 0.05}},  // discrete
  };
  for (std::size_t v = 0; v < variants.size(); ++v) {
    Diagram d;
    d.add("Step", "r", {{"time", 0.0}, {"final", 1.0}});
    d.add("PID", "pid", variants[v]);
    d.add("TransferFunction", "plant", {{"num", {1.0}}, {"den", {1.0, 1.0, 1.0}}});
    if (variants[v].value("input", "") == "error") {
      d.add("Sum", "e", {{"signs", "+-"}});
      d.connect("r.y", "e.u1");
      d.connect("plant.y", "e.u2");
      d.connect("e.y", "pid.e");
    } else {
      d.connect("r.y", "pid.r");
      d.connect("plant.y", "pid.y");
    }
    d.connect("pid.u", "plant.u");
    // Early the limits are active (a unit error), later the output is inside them.
    check_partials(d, {0.3, 1.0, 4.0}, "PID variant " + std::to_string(v));
  }
}

TEST(Partials, PolynomialAndQuadraticMapWithAndWithoutTheClamp) {
  Diagram d;
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("Integrator", "v", {{"x0", {1.0}}});  // v = 1
  d.add("Integrator", "x", {{"x0", {0.2}}});  // x = 0.2 + t
  d.add("QuadraticMap", "q", {{"lower", 0.0}});
  d.add("Polynomial", "p", {{"coeffs", {0.5, -1.0, 0.2, 1.0}}});  // x_dot unconnected
  d.add("Mux", "m", {{"widths", {1.0, 1.0, 1.0, 1.0, 1.0, 1.0}}});
  d.add("Integrator", "acc", {{"x0", {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}}});
  d.connect("zero.y", "v.u");
  d.connect("v.y", "x.u");
  d.connect("x.y", "q.x");
  d.connect("v.y", "q.x_dot");
  d.connect("x.y", "p.x");
  d.connect("q.y", "m.u1");
  d.connect("q.slope", "m.u2");
  d.connect("q.rate", "m.u3");
  d.connect("p.y", "m.u4");
  d.connect("p.slope", "m.u5");
  d.connect("p.rate", "m.u6");
  d.connect("m.y", "acc.u");
  // x = 0.3: the clamp inactive (p(x) > 0); x = 1.4: clamped (eq. 24 is negative there).
  check_partials(d, {0.1, 1.2}, "polynomial maps");
}

TEST(Partials, BallScrewActuatorInAndOutOfItsVoltageLimit) {
  Diagram d;
  d.add("Step", "r", {{"time", 0.0}, {"final", 0.05}});
  d.add("Sum", "e", {{"signs", "+-"}});
  d.add("Gain", "k", {{"k", 400.0}});
  d.add("Sine", "load", {{"amplitude", 5.0}, {"frequency", 3.0}});
  d.add("BallScrewActuator", "act", {{"v_max", 5.0}});
  d.add("Integrator", "tq", {{"x0", {0.0, 0.0}}});
  d.add("Mux", "m", {{"widths", {1.0, 1.0}}});
  d.connect("r.y", "e.u1");
  d.connect("act.position", "e.u2");
  d.connect("e.y", "k.u");
  d.connect("k.y", "act.V");
  d.connect("load.y", "act.load");
  d.connect("act.torque", "m.u1");
  d.connect("act.velocity", "m.u2");
  d.connect("m.y", "tq.u");
  check_partials(d, {0.002, 0.5}, "ball screw", 0.001);
}

TEST(Partials, SlidingModeControllerFilteredAndWithMeasuredDerivative) {
  for (bool measured : {false, true}) {
    Diagram d;
    d.add("Step", "r", {{"time", 0.0}, {"final", 1.0}});
    d.add("Sine", "rd", {{"amplitude", 0.1}});
    d.add("SlidingModeController", "smc",
          {{"w_n", 2.0}, {"zeta", 0.7}, {"lambda", 1.0}, {"boundary", 0.05}, {"tau", 0.05}});
    d.add("TransferFunction", "plant",
          {{"num", {4.0}}, {"den", {1.0, 2.8, 4.0}}, {"output_derivative", true}});
    d.add("Integrator", "obs", {{"x0", {0.0, 0.0, 0.0}}});
    d.add("Mux", "m", {{"widths", {1.0, 1.0, 1.0}}});
    d.connect("r.y", "smc.y_ref");
    d.connect("rd.y", "smc.yref_dot");
    d.connect("rd.y", "smc.yref_ddot");
    d.connect("plant.y", "smc.y");
    if (measured) d.connect("plant.dy", "smc.y_dot");
    d.connect("smc.u", "plant.u");
    d.connect("smc.S", "m.u1");
    d.connect("smc.e", "m.u2");
    d.connect("smc.e_dot", "m.u3");
    d.connect("m.y", "obs.u");
    check_partials(d, {0.2, 3.0}, measured ? "SMC, measured y_dot" : "SMC, filtered y_dot");
  }
}

TEST(Partials, IdealSignSlidingModeControllersBeforeTheySlide) {
  // boundary = 0: the switching term is the mode (+-1), so it adds nothing to the partials.
  Diagram d;
  d.add("Step", "r", {{"time", 0.0}, {"final", 1.0}});
  d.add("SlidingModeController", "smc",
        {{"w_n", 2.0}, {"zeta", 0.7}, {"lambda", 1.0}, {"boundary", 0.0}, {"tau", 0.05}});
  d.add("DelayRobustSMC", "drs",
        {{"w_n1", 1.5},
         {"w_n2", 2.5},
         {"zeta_1", 0.5},
         {"zeta_2", 0.9},
         {"lambda", 1.0},
         {"eta", 0.1},
         {"boundary", 0.0}});
  d.add("TransferFunction", "plant",
        {{"num", {4.0}}, {"den", {1.0, 2.8, 4.0}}, {"output_derivative", true}});
  d.add("Integrator", "obs", {{"x0", {0.0}}});
  d.connect("r.y", "smc.y_ref");
  d.connect("plant.y", "smc.y");
  d.connect("smc.u", "plant.u");
  d.connect("r.y", "drs.y_ref");
  d.connect("plant.y", "drs.y_pred");
  d.connect("plant.dy", "drs.yd_pred");
  d.connect("drs.u", "obs.u");
  check_partials(d, {0.05}, "ideal-sign SMCs");
}

TEST(Partials, DelayRobustSmcWithOutputPredictorAndTransportDelay) {
  for (double delay : {0.0, 0.1}) {
    Diagram d;
    d.add("Step", "r", {{"time", 0.0}, {"final", 1.0}});
    d.add("DelayRobustSMC", "smc",
          {{"w_n1", 1.5},
           {"w_n2", 2.5},
           {"zeta_1", 0.5},
           {"zeta_2", 0.9},
           {"lambda", 1.0},
           {"eta", 0.1},
           {"boundary", 0.05}});
    d.add("OutputPredictor", "pred", {{"wn", 2.0}, {"zeta", 0.7}, {"delay", delay}});
    d.add("TransportDelay", "td", {{"delay", delay}});
    d.add("TransferFunction", "plant",
          {{"num", {4.0}}, {"den", {1.0, 2.8, 4.0}}, {"output_derivative", true}});
    d.add("Integrator", "obs", {{"x0", {0.0, 0.0, 0.0}}});
    d.add("Mux", "m", {{"widths", {1.0, 1.0, 1.0}}});
    d.connect("r.y", "smc.y_ref");
    d.connect("pred.y_pred", "smc.y_pred");
    d.connect("pred.yd_pred", "smc.yd_pred");
    d.connect("smc.u", "td.u");
    d.connect("smc.u", "pred.u");
    d.connect("td.y", "plant.u");
    d.connect("plant.y", "pred.y");
    d.connect("plant.dy", "pred.y_dot");
    d.connect("smc.S", "m.u1");
    d.connect("smc.e", "m.u2");
    d.connect("smc.rho", "m.u3");
    d.connect("m.y", "obs.u");
    check_partials(d, {0.05, 0.6, 2.0}, "delay-robust SMC, delay " + std::to_string(delay));
  }
  // The predictor's yd_pred without y_dot: the model's own velocity.
  Diagram d;
  d.add("Sine", "u", {});
  d.add("OutputPredictor", "pred", {{"wn", 2.0}, {"zeta", 0.3}});
  d.add("TransferFunction", "plant", {{"num", {1.0}}, {"den", {0.5, 1.0}}});
  d.add("Integrator", "obs", {{"x0", {0.0, 0.0}}});
  d.add("Mux", "m", {{"widths", {1.0, 1.0}}});
  d.connect("u.y", "pred.u");
  d.connect("u.y", "plant.u");
  d.connect("plant.y", "pred.y");
  d.connect("pred.y_pred", "m.u1");
  d.connect("pred.yd_pred", "m.u2");
  d.connect("m.y", "obs.u");
  check_partials(d, {0.4}, "predictor without y_dot");
}

TEST(Partials, DerivativeRecorderAndDelays) {
  Diagram d;
  d.add("Sine", "src", {{"frequency", 2.0}});
  d.add("Integrator", "a", {{"x0", {0.5, -0.5}}});
  d.add("Derivative", "der", {{"tau", 0.05}, {"width", 2}});
  d.add("Recorder", "rec", {{"width", 2}});
  d.add("TransportDelay", "td0", {{"delay", 0.0}, {"width", 2}});
  d.add("TransportDelay", "td", {{"delay", 0.2}, {"width", 2}});
  d.add("ZeroOrderHold", "zoh", {{"sample_time", 0.1}, {"width", 2}});
  d.add("UnitDelay", "ud", {{"sample_time", 0.1}, {"width", 2}});
  d.add("Memory", "mem", {{"width", 2}});
  d.add("HitCrossing", "hit", {{"level", 0.2}});
  d.add("Demux", "dm", {{"widths", {1.0, 1.0}}});
  d.add("Mux", "mx", {{"widths", {1.0, 1.0}}});
  d.add("Gain", "g", {{"k", -0.5}, {"width", 2}});
  d.add("Sum", "s", {{"signs", "+++++++"}, {"width", 2}});
  d.add("Integrator", "b", {{"x0", {0.0, 0.0}}});
  d.connect("a.y", "dm.u");
  d.connect("dm.y1", "hit.u");
  d.connect("src.y", "mx.u1");
  d.connect("hit.count", "mx.u2");
  d.connect("a.y", "rec.u");
  d.connect("rec.y", "g.u");
  d.connect("g.y", "s.u1");
  d.connect("mx.y", "s.u2");
  d.connect("a.y", "td0.u");
  d.connect("td0.y", "s.u3");
  d.connect("a.y", "td.u");
  d.connect("td.y", "s.u4");
  d.connect("zoh.y", "s.u5");
  d.connect("a.y", "zoh.u");
  d.connect("a.y", "ud.u");
  d.connect("ud.y", "s.u6");
  d.connect("a.y", "mem.u");
  d.connect("mem.y", "s.u7");
  d.connect("s.y", "a.u");
  d.connect("a.y", "der.u");
  d.connect("der.y", "b.u");
  check_partials(d, {0.15, 0.75}, "derivative, recorder, delays");
}

TEST(Partials, TimeTableAndDisturbanceSourceFeedingAnIntegrator) {
  Diagram d;
  d.add("TimeTable", "tt", {{"time", {0.0, 0.5, 1.0}}, {"values", {0.0, 1.0, -1.0}}});
  d.add("DisturbanceSource", "dist", {{"kind", "noise"}, {"onset", 0.1}});
  d.add("Integrator", "x", {{"x0", {0.0, 1.0}}});
  d.add("Mux", "m", {{"widths", {1.0, 1.0}}});
  d.add("StateSpace", "ss",
        {{"A", {{-1.0}}}, {"B", {{1.0, 1.0}}}, {"C", {{1.0}}}, {"D", {{0.0, 0.0}}}});
  d.connect("tt.y", "m.u1");
  d.connect("dist.y", "m.u2");
  d.connect("m.y", "x.u");
  d.connect("x.y", "ss.u");
  check_partials(d, {0.3, 0.8}, "sources");
}

TEST(Partials, LookupTablesInsideClippedAndExtrapolated) {
  const Json bp = {-1.0, 0.0, 0.5, 2.0}, v = {1.0, -0.5, 2.0, 0.0};
  for (const char* method : {"linear", "cubic"})
    for (const char* ex : {"clip", "linear"}) {
      const Json p = {{"breakpoints", bp}, {"table", v}, {"method", method}, {"extrapolation", ex}};
      const std::string what = std::string("lookup1d ") + method + "/" + ex;
      check_partials(loop_through("Lookup1D", p, 0.3), {0.2, 0.7}, what + " inside");
      check_partials(loop_through("Lookup1D", p, 3.0, 0.1), {0.2}, what + " above");
      check_partials(loop_through("Lookup1D", p, -2.0, 0.1), {0.2}, what + " below");
    }
  // Nearest from 0.3 with x' = sine + y, away from the midpoint 0.25 (with x' = sine - y the
  // jump there is a sliding mode, which chatters).
  check_partials(
      loop_through("Lookup1D", {{"breakpoints", bp}, {"table", v}, {"method", "nearest"}}, 0.3,
                   -1.0),
      {0.2}, "lookup1d nearest");
  for (const char* method : {"linear", "nearest"})
    for (const Json& x0 : {Json{0.3, 0.2}, Json{3.0, -2.0}}) {
      Diagram d;
      d.add("Integrator", "x", {{"x0", x0}});
      d.add("Demux", "dm", {{"widths", {1.0, 1.0}}});
      d.add("Lookup2D", "lut",
            {{"row_breakpoints", {-1.0, 0.0, 1.0}},
             {"column_breakpoints", {-0.5, 0.5, 1.5}},
             {"table", {{1.0, 2.0, -1.0}, {0.0, 3.0, 1.0}, {2.5, -0.5, 0.0}}},
             {"method", method},
             {"extrapolation", std::string(method) == "linear" ? "linear" : "clip"}});
      d.add("Gain", "g", {{"k", {{-0.2}, {0.1}}}});
      d.connect("x.y", "dm.u");
      d.connect("dm.y1", "lut.u1");
      d.connect("dm.y2", "lut.u2");
      d.connect("lut.y", "g.u");
      d.connect("g.y", "x.u");
      check_partials(d, {0.1}, std::string("lookup2d ") + method + " from " + x0.dump());
    }
}

TEST(Partials, VariableTransportDelayWithAStateDependentDelay) {
  // x' = -0.5 x + u(t - d), d = 0.4 + 0.2 x: dy/dd = -u'(t - d) reaches x through d.
  Diagram d;
  d.add("Sine", "src", {{"frequency", 1.5}});
  d.add("Integrator", "x", {{"x0", {0.5}}});
  d.add("Gain", "k", {{"k", 0.2}});
  d.add("Constant", "c", {{"value", {0.4}}});
  d.add("Sum", "dsum", {{"signs", "++"}});
  d.add("VariableTransportDelay", "vtd", {{"max_delay", 1.0}});
  d.add("Gain", "damp", {{"k", -0.5}});
  d.add("Sum", "s", {{"signs", "++"}});
  d.connect("src.y", "vtd.u");
  d.connect("x.y", "k.u");
  d.connect("k.y", "dsum.u1");
  d.connect("c.y", "dsum.u2");
  d.connect("dsum.y", "vtd.d");
  d.connect("x.y", "damp.u");
  d.connect("damp.y", "s.u1");
  d.connect("vtd.y", "s.u2");
  d.connect("s.y", "x.u");
  check_partials(d, {1.3, 2.1}, "variable transport delay");
}

// Every registered type, built with its defaults (or, where a default is not valid, minimal
// parameters) and a few variants that change the pattern: it gives its partials, or its
// pattern is empty (it depends on nothing at the same instant).
TEST(Partials, EveryRegisteredBlockGivesPartialsOrDependsOnNothing) {
  // Deliberate exceptions, with the reason.
  const std::map<std::string, std::string> exceptions = {
      {"StepInfo",
       "an observer: its outputs are running extremes and level times of u kept in its Work, "
       "differentiated numerically if anything ever reads them"},
      {"Fcn",
       "a run-time expression (muParser): no symbolic derivative, differentiated numerically "
       "along the colouring directions"},
  };
  const std::vector<std::pair<std::string, Json>> variants = {
      {"Gain", {{"k", {{1.0, 0.0}, {0.0, 2.0}}}}},
      {"Integrator", {{"x0", {0.0, 0.0}}, {"upper", 1.0}, {"reset", "either"}}},
      {"PID", {{"kd", 1.0}, {"u_max", 1.0}, {"anti_windup", "clamping"}}},
      {"PID", {{"kd", 1.0}, {"u_max", 1.0}, {"anti_windup", "back_calculation"}}},
      {"PID", {{"input", "error"}, {"sample_time", 0.1}}},
      {"TransferFunction", {{"num", {1.0}}, {"den", {1.0, 2.0, 1.0}}, {"output_derivative", true}}},
      {"TransferFunction", {{"num", {1.0, 2.0}}, {"den", {1.0, 1.0}}}},
      {"StateSpace", {{"A", Json::array()}, {"D", {{2.0}}}}},
      {"TransportDelay", {{"delay", 0.0}}},
      {"VariableTransportDelay", {{"width", 2}, {"interpolation", "linear"}}},
      {"OutputPredictor", {{"delay", 0.5}}},
      {"QuadraticMap", {{"lower", 0.0}}},
      {"Lookup1D",
       {{"breakpoints", {0.0, 1.0, 2.0}},
        {"table", {0.0, 1.0, 0.0}},
        {"method", "cubic"},
        {"extrapolation", "linear"},
        {"width", 2}}},
      {"Lookup2D",
       {{"row_breakpoints", {0.0, 1.0}},
        {"column_breakpoints", {0.0, 1.0}},
        {"table", {{0.0, 1.0}, {1.0, 2.0}}},
        {"method", "nearest"}}},
      {"SlidingModeController", {{"w_n", 1.0}, {"zeta", 1.0}, {"lambda", 1.0}, {"boundary", 0.0}}},
      {"BallScrewActuator", {{"v_max", 10.0}}},
      {"MinMax", {{"inputs", 3}, {"width", 2}}},
      {"Switch", {{"width", 3}}},
      {"MultiportSwitch", {{"inputs", 3}, {"width", 2}}},
  };
  const Registry& r = default_registry();
  std::vector<std::pair<std::string, Json>> cases;
  for (const auto& name : r.names()) cases.push_back({name, buildable_params(r.get(name))});
  for (const auto& [name, extra] : variants) {
    Json params = r.get(name).defaults;
    for (const auto& [k, v] : extra.items()) params[k] = v;
    cases.push_back({name, params});
  }
  std::set<std::string> seen;
  for (const auto& [name, params] : cases) {
    std::shared_ptr<Block> b;
    try {
      b = r.get(name).create(params);
    } catch (const Error& e) {
      ADD_FAILURE() << name << " with " << params.dump() << ": " << e.what();
      continue;
    }
    seen.insert(name);
    if (exceptions.count(name)) continue;
    EXPECT_TRUE(b->provides_partials() || b->jacobian_pattern().empty())
        << name << " with " << params.dump() << " has a pattern of " << b->jacobian_pattern().size()
        << " entries but gives no partials";
    if (b->declares_pattern())
      for (const Partial& p : b->jacobian_pattern())  // outputs on their feedthrough only
        if (p.of_port >= 0 && p.wrt_port >= 0) {
          const auto& ft = b->outputs()[p.of_port].feedthrough;
          EXPECT_NE(std::find(ft.begin(), ft.end(), p.wrt_port), ft.end()) << name;
        }
  }
  EXPECT_EQ(seen.size(), r.names().size());
  for (const auto& [name, reason] : exceptions) EXPECT_TRUE(seen.count(name)) << name;
}

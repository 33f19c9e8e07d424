// linearize() (blocksim/linearize.hpp) against closed forms: the paper's DC-motor plant and PI
// loop (transfer functions at points of the imaginary axis), a Saturation in and out of its
// limit, the brake's quadratic pressure map (its slope at the operating point); refusals.
#include "blocksim/linearize.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "linear_response.hpp"
#include "test_support.hpp"

using namespace blocksim;
using cd = std::complex<double>;

namespace {

constexpr double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274;
const std::vector<double> kDen = {J * L, J* R + b* L, b* R + K* K, 0.0};

cd plant(cd s) { return K / (s * ((J * s + b) * (L * s + R) + K * K)); }

// The paper's DC-motor position loop: PI on the shaft angle, unit step reference.
Diagram pi_loop(double kp, double ki) {
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("PID", "pid", {{"kp", kp}, {"ki", ki}});
  d.add("TransferFunction", "motor", {{"num", {K}}, {"den", kDen}});
  d.connect("ref.y", "pid.r");
  d.connect("motor.y", "pid.y");
  d.connect("pid.u", "motor.u");
  return d;
}

LinearizeOptions start() {
  LinearizeOptions o;
  o.at_start = true;
  return o;
}

SimOptions options() {
  SimOptions o;
  o.t_end = 0.01;
  return o;
}

}  // namespace

TEST(Linearize, TheDcMotorPlantIsItsTransferFunction) {
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("TransferFunction", "motor", {{"num", {K}}, {"den", kDen}});
  d.connect("u.y", "motor.u");
  const LinearModel lm = linearize(Model(d), {"u.y"}, {"motor.y"}, options(), start());
  ASSERT_EQ(lm.states.size(), 3u);
  EXPECT_EQ(lm.states[0], "motor[0]");
  EXPECT_EQ(lm.inputs, std::vector<std::string>{"u.y"});
  for (double w : {1.0, 30.0, 188.3, 1e4, 1e6}) {
    const cd s(0.0, w), g = linear_response(lm, s);
    EXPECT_LT(std::abs(g - plant(s)), 1e-9 * std::abs(plant(s))) << "w = " << w;
  }
}

TEST(Linearize, ThePiLoopFromItsReferenceIsTheClosedLoop) {
  const double kp = 17, ki = 200;
  const Diagram d = pi_loop(kp, ki);
  // At a point of the run (the loop is linear: the same anywhere).
  const LinearModel lm = linearize(Model(d), {"ref.y"}, {"motor.y"}, options());
  EXPECT_EQ(lm.t, 0.01);
  for (double w : {0.5, 50.0, 188.3, 3e3}) {
    const cd s(0.0, w), open = (kp + ki / s) * plant(s), closed = open / (1.0 + open);
    EXPECT_LT(std::abs(linear_response(lm, s) - closed), 1e-8 * std::abs(closed)) << w;
  }
}

TEST(Linearize, ASaturationPassesInsideItsLimitsAndBlocksOutside) {
  for (double u0 : {0.5, 2.0, -3.0}) {
    Diagram d;
    d.add("Constant", "c", {{"value", u0}});
    d.add("Saturation", "sat", {{"lower", -1.0}, {"upper", 1.0}});
    d.add("Gain", "k", {{"k", 3.0}});
    d.connect("c.y", "sat.u");
    d.connect("sat.y", "k.u");
    const LinearModel lm = linearize(Model(d), {"c.y"}, {"k.y", "sat.y"}, options(), start());
    ASSERT_EQ(lm.D.size(), 2u);
    const double inside = std::fabs(u0) < 1 ? 1.0 : 0.0;
    EXPECT_DOUBLE_EQ(lm.D[0], 3.0 * inside) << u0;
    EXPECT_DOUBLE_EQ(lm.D[1], inside) << u0;
  }
}

TEST(Linearize, TheBrakePressureMapGivesItsSlopeAtTheOperatingPoint) {
  // Eq. (24); the actuator rests at 3.08382 (p = 0, on the clamp) and holds 4 MPa at x0.
  const double fa = 1.374, fb = -5.138, fc = 2.778;
  const double x0 = (-fb + std::sqrt(fb * fb - 4 * fa * (fc - 4))) / (2 * fa);
  Diagram d;
  d.add("Constant", "position", {{"value", x0}});
  d.add("QuadraticMap", "pressure", {{"a", fa}, {"b", fb}, {"c", fc}, {"lower", 0.0}});
  d.connect("position.y", "pressure.x");
  const LinearModel lm = linearize(Model(d), {"position.y"}, {"pressure.y"}, options(), start());
  EXPECT_NEAR(lm.D[0], 2 * fa * x0 + fb, 1e-12);
  // At rest the map sits on its clamp (p = 0): no slope.
  Diagram rest;
  rest.add("Constant", "position", {{"value", 3.0}});
  rest.add("QuadraticMap", "pressure", {{"a", fa}, {"b", fb}, {"c", fc}, {"lower", 0.0}});
  rest.connect("position.y", "pressure.x");
  EXPECT_EQ(linearize(Model(rest), {"position.y"}, {"pressure.y"}, options(), start()).D[0], 0.0);
}

TEST(Linearize, DelaysAndUnknownSignalsAreRefusedClearly) {
  Diagram d;
  d.add("Step", "u", {{"time", 0.0}});
  d.add("TransportDelay", "delay", {{"delay", 0.2}});
  d.add("Integrator", "x");
  d.connect("u.y", "delay.u");
  d.connect("delay.y", "x.u");
  const Model m(d);
  EXPECT_THROW_MSG(linearize(m, {"u.y"}, {"x.y"}, options()), DiagramError,
                   "block \"delay\" (type TransportDelay) delays its input", "Pade");
  Diagram e;
  e.add("Step", "u", {{"time", 0.0}});
  e.add("Integrator", "x");
  e.connect("u.y", "x.u");
  EXPECT_THROW_MSG(linearize(Model(e), {"u.y"}, {"x.z"}, options()), DiagramError,
                   "linearize: output \"x.z\" is no signal", "did you mean \"x.y\"?");
}

TEST(Linearize, AnOpenedLoopGivesTheLoopTransfer) {
  const double kp = 17, ki = 200;
  const Diagram d = pi_loop(kp, ki);
  LinearizeOptions how = start();
  how.open = {"pid.u"};
  // Injected at the controller's output, measured at its driver: -C(s) P(s).
  const LinearModel loop = linearize(Model(d), {"pid.u"}, {"pid.u"}, options(), how);
  // The plant alone, from the opened point to the shaft.
  const LinearModel plant_only = linearize(Model(d), {"pid.u"}, {"motor.y"}, options(), how);
  for (double w : {0.5, 50.0, 188.3, 3e3}) {
    const cd s(0.0, w), cp = (kp + ki / s) * plant(s);
    EXPECT_LT(std::abs(linear_response(loop, s) + cp), 1e-8 * std::abs(cp)) << w;
    EXPECT_LT(std::abs(linear_response(plant_only, s) - plant(s)), 1e-8 * std::abs(plant(s)));
  }
}

TEST(Linearize, PadeCoefficientsAreTheKnownOnes) {
  const double T = 0.2;
  const auto [n1, d1] = pade(T, 1);  // (1 - sT/2) / (1 + sT/2)
  EXPECT_NEAR(n1[0], -T / 2, 1e-15);
  EXPECT_NEAR(n1[1], 1.0, 1e-15);
  EXPECT_NEAR(d1[0], T / 2, 1e-15);
  const auto [n2, d2] = pade(T, 2);  // (1 - sT/2 + (sT)^2/12) / (1 + sT/2 + (sT)^2/12)
  EXPECT_NEAR(n2[0], T * T / 12, 1e-15);
  EXPECT_NEAR(d2[1], T / 2, 1e-15);
  EXPECT_NEAR(n2[2], 1.0, 1e-15);
  EXPECT_THROW(pade(T, 0), ParamError);
}

TEST(Linearize, ADelayBecomesItsPadeApproximation) {
  const double T = 0.2;
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("TransportDelay", "delay", {{"delay", T}});
  d.add("Integrator", "x");
  d.connect("u.y", "delay.u");
  d.connect("delay.y", "x.u");
  for (int order : {1, 3, 6}) {
    LinearizeOptions how = start();
    how.pade_order = order;
    const LinearModel lm = linearize(Model(d), {"u.y"}, {"x.y"}, options(), how);
    ASSERT_EQ(lm.states.size(), 1u + order);
    EXPECT_EQ(lm.states.back(), "delay.pade[" + std::to_string(order - 1) + "]");
    const auto [num, den] = pade(T, order);
    auto poly = [](const std::vector<double>& c, cd s) {
      cd v = 0;
      for (double a : c) v = v * s + a;
      return v;
    };
    for (double w : {0.1, 3.0, 30.0, 300.0}) {
      const cd s(0.0, w), want = poly(num, s) / poly(den, s) / s;
      EXPECT_LT(std::abs(linear_response(lm, s) - want), 1e-10 * std::abs(want))
          << "order " << order << ", w = " << w;
    }
  }
}

namespace {

// y = u^3 with no partial derivatives: linearize() differentiates it numerically.
class Cube : public Block {
 public:
  Cube() {
    add_input("u");
    add_output("y");
  }
  void calc_output(const Context& ctx, int, double* y) const override {
    y[0] = ctx.in(0) * ctx.in(0) * ctx.in(0);
  }
};

}  // namespace

TEST(Linearize, BlocksWithoutPartialsByCentralDifferences) {
  for (double c : {0.3, 2.0, 40.0}) {
    Diagram d;
    d.add("Constant", "u", {{"value", c}});
    d.add_block("cube", std::make_shared<Cube>(), "Cube");
    d.connect("u.y", "cube.u");
    const LinearModel lm = linearize(Model(d), {"u.y"}, {"cube.y"}, options(), start());
    EXPECT_NEAR(lm.D[0], 3 * c * c, 1e-9 * 3 * c * c) << "u = " << c;  // forward: ~1e-8
  }
}

TEST(Linearize, ModelsBeyondTheDenseLimitAreRefusedBeforeAnyWork) {
  // 4001 integrators, one input and one output: 4002 x 4002 > kMaxLinearEntries (16e6).
  Diagram d;
  d.add("Constant", "u", {{"value", 1.0}});
  std::string prev = "u.y";
  for (int i = 0; i < 4001; ++i) {
    const std::string name = "int" + std::to_string(i);
    d.add("Integrator", name);
    d.connect(prev, name + ".u");
    prev = name + ".y";
  }
  const Model m(d);
  EXPECT_THROW_MSG(linearize(m, {"u.y"}, {prev}, SimOptions{}, LinearizeOptions{}), DiagramError,
                   "4001 states, 1 inputs and 1 outputs", "smaller part");
}

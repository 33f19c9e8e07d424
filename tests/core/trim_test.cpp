// trim() (blocksim/trim.hpp) against closed forms: the brake of the paper's E2 at 4 MPa (the
// actuator position where the quadratic map gives 4, zero speed and voltage), E3's loop holding
// 4 MPa against the load torque (the voltage that balances it), a steady run from the trimmed
// point; a PI loop with its output freed, whose integrator is solved so that a run from the
// point starts at rest (no jump of the output); a vehicle at constant speed (a non-zero
// derivative); free signals that cannot be made consistent; an unreachable target reported by
// name; refusals.
#include "blocksim/trim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

constexpr double fa = 1.374, fb = -5.138, fc = 2.778;
// Where f(x) = fa x^2 + fb x + fc = 4 on the upper branch.
const double kPosition4 = (-fb + std::sqrt(fb * fb - 4 * fa * (fc - 4))) / (2 * fa);

DiagramFile paper(const std::string& name) {
  return load_diagram_file(std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/paper/" + name);
}

double state(const TrimResult& r, const std::string& name) {
  for (std::size_t i = 0; i < r.states.size(); ++i)
    if (r.states[i] == name) return r.x[i];
  ADD_FAILURE() << "no state " << name;
  return NAN;
}

// Over a run, the largest deviation of a logged signal from its value at the start.
double largest_drift(const Result& r, const std::string& signal) {
  const auto& v = r.column(signal);
  double worst = 0.0;
  for (double x : v) worst = std::max(worst, std::fabs(x - v.front()));
  return worst;
}

}  // namespace

TEST(Trim, TheBrakeAt4MPaWithTheVoltageFree) {
  const DiagramFile f = paper("e2_pid.json");
  TrimOptions t;
  t.targets = {{"pressure.y", 4.0}};
  t.free = {"pid.u"};
  const TrimResult r = trim(*f.model, t, f.options);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(state(r, "actuator[0]"), kPosition4, 1e-9);  // 3.96390...
  EXPECT_NEAR(state(r, "actuator[1]"), 0.0, 1e-9);
  ASSERT_EQ(r.free, std::vector<std::string>{"pid.u"});
  EXPECT_NEAR(r.u[0], 0.0, 1e-9);  // no load: no torque at rest
  EXPECT_LE(r.residual, 1e-10);
  EXPECT_EQ(r.equations[r.states.size()], "pressure.y = 4");
  EXPECT_EQ(r.equations.back(), "pid.u = its driver's output");
  // A run from the point (the README's command) stays at rest: the PID's output is what its
  // states give, no jump at t = 0.
  SimOptions o = tight_options(3.0, 0.01);
  o.initial_state = r.operating_point;
  const Result run = simulate(*f.model, o);
  EXPECT_NEAR(run.column("pid.u").front(), r.u[0], 1e-12);
  for (const std::string s : {"pid.u", "pressure.y", "actuator.position", "actuator.velocity"})
    EXPECT_LE(largest_drift(run, s), 1e-9) << s;
}

TEST(Trim, TheClosedLoopHolds4MPaAgainstTheLoad) {
  // E3 after the load step (60 % of the maximum torque, 528): the PID's integral settles where
  // the voltage balances it, V = 528 / (K_a K_i) = 0.6.
  const DiagramFile f = paper("e3_pid.json");
  SimOptions o = f.options;
  o.t_start = 6.0;
  TrimOptions t;
  t.targets = {{"pressure.y", 4.0}};
  const TrimResult r = trim(*f.model, t, o);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(state(r, "actuator[0]"), kPosition4, 1e-9);
  // A run from the operating point stays there.
  o.t_end = 8.0;
  o.initial_state = r.operating_point;
  const Result run = simulate(*f.model, o);
  for (double tq : {6.0, 7.0, 8.0}) {
    EXPECT_NEAR(run.at("pressure.y", tq), 4.0, 1e-8) << tq;
    EXPECT_NEAR(run.at("pid.u", tq), 0.6, 1e-8) << tq;
  }
}

TEST(Trim, AnUnreachableTargetIsReportedByName) {
  // The map is clamped at 0: no position gives -1 MPa.
  const DiagramFile f = paper("e2_pid.json");
  TrimOptions t;
  t.targets = {{"pressure.y", -1.0}};
  t.free = {"pid.u"};
  const TrimResult r = trim(*f.model, t, f.options);
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.unmet.empty());
  EXPECT_TRUE(std::any_of(r.unmet.begin(), r.unmet.end(), [](const std::string& u) {
    return u.find("pressure.y = -1") != std::string::npos;
  })) << r.unmet.front();
  EXPECT_NE(r.message.find("least-squares minimum"), std::string::npos) << r.message;
}

TEST(Trim, AFreeSignalWhoseDriverHasNoStateIsReportedInconsistent) {
  // dx/dt = (u - x) / 2, y = x: y = 3 needs u = 3, but the Constant driving u computes 0
  // whatever trim does, so a run from the point would not start at rest.
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("TransferFunction", "lag",
        {{"num", std::vector<double>{1.0}}, {"den", std::vector<double>{2.0, 1.0}}});
  d.connect("u.y", "lag.u");
  TrimOptions t;
  t.targets = {{"lag.y", 3.0}};
  t.free = {"u.y"};
  const TrimResult r = trim(Model(d), t, SimOptions{});
  EXPECT_FALSE(r.ok);
  EXPECT_NEAR(r.u[0], 3.0, 1e-12);  // the first phase's point is kept
  EXPECT_NEAR(r.x[0], 3.0, 1e-12);
  ASSERT_EQ(r.inconsistent.size(), 1u);
  EXPECT_NE(
      r.inconsistent[0].find("u.y: held at 3, but block \"u\" (type Constant) computes 0 there"),
      std::string::npos)
      << r.inconsistent[0];
  EXPECT_NE(r.inconsistent[0].find("no continuous state moves its output toward it"),
            std::string::npos)
      << r.inconsistent[0];
  ASSERT_EQ(r.unmet.size(), 1u);
  EXPECT_NE(r.unmet[0].find("u.y = its driver's output (residual -3)"), std::string::npos)
      << r.unmet[0];
  // The start check: d(lag)/dt = (0 - 3) / 2 as a run from the point starts.
  EXPECT_NE(r.message.find("would not start at rest: d(lag)/dt = -1.5 there, not 0"),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("as u.y starts at 0, not at the held 3"), std::string::npos)
      << r.message;
  ASSERT_EQ(r.start_dx.size(), 1u);
  EXPECT_DOUBLE_EQ(r.start_dx[0], -1.5);
}

TEST(Trim, BadRequestsAreRefusedClearly) {
  const DiagramFile e2 = paper("e2_pid.json"), e4 = paper("e4_pid.json");
  TrimOptions t;
  t.targets = {{"pressure.z", 4.0}};
  EXPECT_THROW_MSG(trim(*e2.model, t, e2.options), DiagramError, "trim: target \"pressure.z\"",
                   "pressure.y");
  t.targets = {{"pressure.y", 4.0}};
  t.free = {"pid.v"};
  EXPECT_THROW_MSG(trim(*e2.model, t, e2.options), DiagramError, "trim: free signal");
  t.free = {};
  EXPECT_THROW_MSG(trim(*e4.model, t, e4.options), DiagramError, "block \"delay\"", "without it");
  t.tolerance = 0;
  EXPECT_THROW_MSG(trim(*e2.model, t, e2.options), ParamError, "tolerance");
}

namespace {

// A chain of n first-order lags from a constant: n states.
Diagram lag_chain(int n) {
  Diagram d;
  d.add("Constant", "u", {{"value", 1.0}});
  std::string prev = "u.y";
  for (int i = 0; i < n; ++i) {
    const std::string name = "lag" + std::to_string(i);
    d.add("TransferFunction", name,
          {{"num", std::vector<double>{1.0}}, {"den", std::vector<double>{1.0, 1.0}}});
    d.connect(prev, name + ".u");
    prev = name + ".y";
  }
  return d;
}

}  // namespace

TEST(Trim, ModelsBeyondTheDenseLimitAreRefusedBeforeAnyWork) {
  // 2001 states and one target: 2002 x 2001 Jacobian entries > kMaxTrimEntries (4e6).
  const Model m(lag_chain(2001));
  TrimOptions t;
  t.targets = {{"lag0.y", 1.0}};
  EXPECT_THROW_MSG(trim(m, t, SimOptions{}), DiagramError, "2002 equations in 2001 unknowns",
                   "smaller part");
  const Model fits(lag_chain(1000));  // and below it, the chain trims (every lag at 1)
  const TrimResult r = trim(fits, t, SimOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.x.back(), 1.0, 1e-12);
}

TEST(Trim, CtrlCStopsTheIterations) {
  // A trim makes no solver calls: the interrupt is polled at every trial point.
  const DiagramFile f = paper("e2_pid.json");
  SimOptions o = f.options;
  int polls = 0;
  o.interrupt = [&polls] { return ++polls > 3; };
  TrimOptions t;
  t.targets = {{"pressure.y", 4.0}};
  t.free = {"pid.u"};
  EXPECT_THROW_MSG(trim(*f.model, t, o), Interrupted, "trim interrupted after");
  o.interrupt = [] { return true; };
  EXPECT_THROW_MSG(trim(*f.model, t, o), Interrupted, "trim interrupted after 0 iterations");
}

namespace {

// A PI loop on a first-order plant with an offset: y' = (K (u - 700) - y) / tau, the PI
// u = kp (r - y) + x_i, x_i' = ki (r - y), r = 2. At rest y = 2 and u = 700 + 2 / K = 733.33...,
// so x_i = u (the proportional term is 0).
constexpr double kPlantGain = 0.06, kTrimmedU = 700.0 + 2.0 / kPlantGain;

Diagram pi_loop(double u_max = kInfinity) {
  Diagram d;
  d.add("Constant", "r", {{"value", 2.0}});
  d.add("PID", "pi", {{"kp", 3.0}, {"ki", 5.0}, {"u_max", u_max}});
  d.add("Constant", "offset", {{"value", 700.0}});
  d.add("Sum", "e", {{"signs", std::string("+-")}});
  d.add("TransferFunction", "plant",
        {{"num", std::vector<double>{kPlantGain}}, {"den", std::vector<double>{0.5, 1.0}}});
  d.connect("r.y", "pi.r");
  d.connect("plant.y", "pi.y");
  d.connect("pi.u", "e.u1");
  d.connect("offset.y", "e.u2");
  d.connect("e.y", "plant.u");
  return d;
}

}  // namespace

TEST(Trim, AFreedPiOutputSolvesTheIntegratorSoThatARunStartsAtRest) {
  const Model m(pi_loop());
  TrimOptions t;
  t.targets = {{"plant.y", 2.0}};
  t.free = {"pi.u"};
  const TrimResult r = trim(m, t, SimOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.inconsistent.empty());
  EXPECT_NEAR(r.u[0], kTrimmedU, 1e-9);
  EXPECT_NEAR(state(r, "pi"), kTrimmedU, 1e-9);  // the integrator, no longer 0
  for (double dx : r.start_dx) EXPECT_LE(std::fabs(dx), 1e-12);
  EXPECT_EQ(r.equations.back(), "pi.u = its driver's output");
  // A run from the operating point stays there: every signal constant to 1e-9 over 5 s, and
  // pi.u starts at the trimmed value (no jump to 0 at t = 0).
  SimOptions o = tight_options(5.0, 0.01);
  o.initial_state = r.operating_point;
  const Result run = simulate(m, o);
  EXPECT_NEAR(run.column("pi.u").front(), kTrimmedU, 1e-9);
  EXPECT_NEAR(run.column("plant.y").front(), 2.0, 1e-12);
  for (const std::string s : {"pi.u", "plant.y", "e.y"})
    EXPECT_LE(largest_drift(run, s), 1e-9) << s;
  const auto& x = run.final_state->blocks;
  for (const BlockSnapshot& b : x)
    for (std::size_t i = 0; i < b.x.size(); ++i)
      EXPECT_NEAR(b.x[i], r.operating_point->blocks[&b - x.data()].x[i], 1e-9) << b.path;
}

TEST(Trim, ASaturatedOrStatelessDriverIsNamedWithItsStates) {
  // The PI's output limited to 500 < 733: saturated, its output does not change with x_i.
  // (At the first phase's point, which is kept, the integrator is still 0; raising it, trim
  // found the output stuck at the limit.)
  TrimOptions t;
  t.targets = {{"plant.y", 2.0}};
  t.free = {"pi.u"};
  const TrimResult sat = trim(Model(pi_loop(500.0)), t, SimOptions{});
  EXPECT_FALSE(sat.ok);
  EXPECT_NEAR(sat.u[0], kTrimmedU, 1e-9);
  ASSERT_EQ(sat.inconsistent.size(), 1u);
  EXPECT_NE(
      sat.inconsistent[0].find("pi.u: held at 733.333, but block \"pi\" (type PID) computes 0 "
                               "there; no continuous state moves its output toward it (none "
                               "drives it, or it saturates)"),
      std::string::npos)
      << sat.inconsistent[0];
  EXPECT_NE(sat.message.find("free signals inconsistent with their drivers: pi.u"),
            std::string::npos)
      << sat.message;
  // A driver whose state the other equations already fix: the plant's output freed too, and
  // e.y = u - 700 targeted at 50. At rest the plant's state follows its input (y = K 50 = 3),
  // while the PI's integrator needs y = r = 2: plant.y held at 2 cannot be made consistent,
  // pi.u still is (x_i = 750).
  TrimOptions t2;
  t2.targets = {{"e.y", 50.0}};
  t2.free = {"plant.y", "pi.u"};
  const TrimResult r = trim(Model(pi_loop()), t2, SimOptions{});
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.inconsistent.size(), 1u) << r.message;
  EXPECT_NE(
      r.inconsistent[0].find("plant.y: held at 2, but block \"plant\" (type TransferFunction) "
                             "computes 3 there; the states it depends on (plant) cannot"),
      std::string::npos)
      << r.inconsistent[0];
  EXPECT_NEAR(r.u[1], 750.0, 1e-9);
  EXPECT_NEAR(state(r, "pi"), 750.0, 1e-9);
}

TEST(Trim, AVehicleAtConstantSpeedHasANonZeroDerivative) {
  // Speed loop: m v' = u - c v under a PI on v (r = 20), position x' = v. At speed 20 the
  // position's derivative is 20, not 0: the PI's integrator holds u = c 20 = 8.
  Diagram d;
  d.add("Constant", "r", {{"value", 20.0}});
  d.add("PID", "pi", {{"kp", 2.0}, {"ki", 1.0}});
  d.add("TransferFunction", "vehicle",
        {{"num", std::vector<double>{1.0}}, {"den", std::vector<double>{100.0, 0.4}}});
  d.add("Integrator", "position");
  d.connect("r.y", "pi.r");
  d.connect("vehicle.y", "pi.y");
  d.connect("pi.u", "vehicle.u");
  d.connect("vehicle.y", "position.u");
  const Model m(d);
  TrimOptions t;
  t.targets = {{"vehicle.y", 20.0}};
  const TrimResult at_rest = trim(m, t, SimOptions{});
  EXPECT_FALSE(at_rest.ok);  // d(position)/dt = 0 contradicts v = 20
  t.derivatives = {{"position", 20.0}};
  const TrimResult r = trim(m, t, SimOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(state(r, "pi"), 0.4 * 20.0, 1e-9);
  EXPECT_NEAR(r.start_dx[2], 20.0, 1e-12);
  EXPECT_EQ(r.equations[2], "d(position)/dt = 20");
  SimOptions o = tight_options(4.0, 0.5);
  o.initial_state = r.operating_point;
  const Result run = simulate(m, o);
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    EXPECT_NEAR(run.column("vehicle.y")[i], 20.0, 1e-9) << run.t[i];
    EXPECT_NEAR(run.column("position.y")[i], state(r, "position") + 20.0 * run.t[i], 1e-8);
  }
  t.derivatives = {{"positon", 1.0}};
  EXPECT_THROW_MSG(trim(m, t, SimOptions{}), DiagramError,
                   "trim: derivative of \"positon\": there is no such state",
                   "did you mean \"position\"");
  t.derivatives = {{"position", 1.0}, {"position", 2.0}};
  EXPECT_THROW_MSG(trim(m, t, SimOptions{}), ParamError, "given twice");
  t.derivatives = {{"position", NAN}};
  EXPECT_THROW_MSG(trim(m, t, SimOptions{}), ParamError, "not finite");
}

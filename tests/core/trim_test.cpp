// trim() (blocksim/trim.hpp) against closed forms: the brake of the paper's E2 at 4 MPa (the
// actuator position where the quadratic map gives 4, zero speed and voltage), E3's loop holding
// 4 MPa against the load torque (the voltage that balances it), a steady run from the trimmed
// point; an unreachable target reported by name; refusals.
#include "blocksim/trim.hpp"

#include <gtest/gtest.h>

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
  EXPECT_EQ(r.equations.back(), "pressure.y = 4");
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
  EXPECT_NE(r.unmet.back().find("pressure.y = -1"), std::string::npos) << r.unmet.back();
  EXPECT_NE(r.message.find("least-squares minimum"), std::string::npos) << r.message;
}

TEST(Trim, ALagWithAFreeInput) {
  // dx/dt = (u - x) / 2, y = x: y = 3 needs u = 3.
  Diagram d;
  d.add("Constant", "u", {{"value", 0.0}});
  d.add("TransferFunction", "lag",
        {{"num", std::vector<double>{1.0}}, {"den", std::vector<double>{2.0, 1.0}}});
  d.connect("u.y", "lag.u");
  TrimOptions t;
  t.targets = {{"lag.y", 3.0}};
  t.free = {"u.y"};
  const TrimResult r = trim(Model(d), t, SimOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(r.u[0], 3.0, 1e-12);
  EXPECT_LE(r.iterations, 2);  // linear: one Newton step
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

// The Zeno guard (core/src/zeno_guard.hpp): a bouncing ball whose bounces accumulate stops with a
// located error before it falls through the floor, its predicted accumulation time against the
// closed form t* = sqrt(2 h0 / g) (1 + 2e / (1 - e)); the ball with a resting mode (the shipped
// diagrams/bouncing_ball_rest.json) comes to rest; periodic events (a relay's limit cycle, a
// Pulse, PWM, sample hits, a chirp's crossings) never trip it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "ball_block.hpp"
#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

using test_blocks::Ball;
using test_blocks::kG;

double accumulation_time(double h0, double e) {
  return std::sqrt(2 * h0 / kG) * (1 + 2 * e / (1 - e));
}

// The accumulation time the guard predicts, read from its message.
double predicted(const std::string& message) {
  const std::string key = "accumulate at t = ";
  const auto at = message.find(key);
  if (at == std::string::npos) return NAN;
  return std::strtod(message.c_str() + at + key.size(), nullptr);
}

DiagramFile ball_file(const std::string& name) {
  return load_diagram_file(std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/" + name);
}

}  // namespace

TEST(Zeno, TheNaiveBallStopsBeforeTheAccumulationWithALocatedMessage) {
  // diagrams/bouncing_ball.json run past t* = 12.8506: without the guard it falls through.
  const DiagramFile f = ball_file("bouncing_ball.json");
  SimOptions o = f.options;
  o.t_end = 20.0;
  const double t_star = accumulation_time(10.0, 0.8);
  try {
    simulate(f.diagram, o);
    FAIL() << "expected the Zeno guard";
  } catch (const SolverError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("accumulating events (Zeno behaviour): block \"v\" (type Integrator): zero "
                     "crossing \"reset\""),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("a ball that comes to rest"), std::string::npos) << m;
    // t* = 12.850588; at the default tolerances (rtol 1e-6) the event times, and so the
    // prediction, are off by 7e-5 s.
    EXPECT_NEAR(predicted(m), t_star, 2e-4) << m;
    EXPECT_LT(e.time(), t_star);
    EXPECT_GT(e.time(), t_star - 0.05);
    ASSERT_TRUE(e.partial_result());
    const Result& r = *e.partial_result();
    EXPECT_FALSE(r.ok);
    const auto& h = r.column("h.y");
    ASSERT_FALSE(h.empty());
    EXPECT_GE(*std::min_element(h.begin(), h.end()), -1e-9);  // never through the floor
    EXPECT_LE(r.t.back(), e.time());
  }
  // Off, the same ball falls through the floor after t* (the h(30) = -1442 m).
  o.zeno_events = 0;
  try {
    const Result r = simulate(f.diagram, o);
    EXPECT_LT(r.at("h.y", 20.0), -10.0);
  } catch (const SolverError&) {  // or another guard stops it: either way not the Zeno one
  }
}

TEST(Zeno, TheAccumulationTimeMatchesTheClosedFormForSeveralRestitutions) {
  for (const auto& [h0, e] : {std::pair{10.0, 0.8}, {2.0, 0.5}, {1.0, 0.9}, {5.0, 0.3}}) {
    Diagram d;
    d.add_block("ball", std::make_shared<Ball>(h0, e), "Ball");
    SimOptions o = tight_options(2 * accumulation_time(h0, e), 0.0);
    const double t_star = accumulation_time(h0, e);
    EXPECT_THROW_MSG(simulate(d, o), SolverError,
                     "block \"ball\" (type Ball): zero crossing \"ground\"", "(falling)");
    try {
      simulate(d, o);
    } catch (const SolverError& err) {
      EXPECT_NEAR(predicted(err.what()), t_star, 1e-6 * t_star) << "e = " << e;  // rtol 1e-10
      EXPECT_LT(err.time(), t_star) << "e = " << e;
      const auto& h = err.partial_result()->column("ball.h");
      EXPECT_GE(*std::min_element(h.begin(), h.end()), -1e-9) << "e = " << e;
    }
  }
}

TEST(Zeno, TheBallWithARestingModeComesToRest) {
  // diagrams/bouncing_ball_rest.json: impacts slower than 0.1 m/s end the bouncing (the 24th,
  // at 14.007 * 0.8^23 = 0.083 m/s), before the naive ball's accumulation time.
  const DiagramFile f = ball_file("bouncing_ball_rest.json");
  const Result r = simulate(f.diagram, f.options);
  ASSERT_TRUE(r.ok) << r.error;
  const double t_star = accumulation_time(10.0, 0.8);
  const double v1 = std::sqrt(2 * kG * 10.0);
  double t_rest = v1 / kG;  // the 24th impact: t1 + sum of 23 gaps 2 e^k v1 / g
  for (int k = 1; k <= 23; ++k) t_rest += 2 * std::pow(0.8, k) * v1 / kG;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (r.t[i] <= t_rest + 1e-6) continue;
    ASSERT_EQ(r.column("h.y")[i], 0.0) << "t = " << r.t[i];
    ASSERT_EQ(r.column("v.y")[i], 0.0) << "t = " << r.t[i];
    ASSERT_EQ(r.column("resting.y")[i], 1.0) << "t = " << r.t[i];
  }
  EXPECT_LT(t_rest, t_star);
  EXPECT_EQ(r.at("h.y", 20.0), 0.0);
  EXPECT_GT(r.at("h.y", t_rest - 0.01), 0.0);            // the last small bounce (0.35 mm)
  EXPECT_NEAR(r.at("h.y", 1.0), 10.0 - 0.5 * kG, 1e-4);  // free fall (rtol 1e-6 of 10 m)
}

namespace {

void expect_runs_to_the_end(Diagram& d, double t_end, const std::string& what,
                            std::size_t min_events = 20) {
  SimOptions o;
  o.t_end = t_end;
  o.output_step = 0.1;
  try {
    const Result r = simulate(d, o);
    EXPECT_TRUE(r.ok) << what;
    EXPECT_GE(r.events.size(), min_events) << what << ": the test needs many events";
  } catch (const SolverError& e) {
    ADD_FAILURE() << what << ": " << e.what();
  }
}

}  // namespace

TEST(Zeno, PeriodicEventsNeverTripTheGuard) {
  {  // A relay with hysteresis around an integrator: a limit cycle of period 4.
    Diagram d;
    d.add("Relay", "relay",
          {{"on_point", 1.0}, {"off_point", -1.0}, {"on_value", -1.0}, {"off_value", 1.0}});
    d.add("Integrator", "x");
    d.connect("relay.y", "x.u");
    d.connect("x.y", "relay.u");
    expect_runs_to_the_end(d, 200.0, "relay limit cycle");
  }
  {  // A Pulse into an integrator (time events).
    Diagram d;
    d.add("Pulse", "p", {{"period", 0.3}, {"duty", 0.2}});
    d.add("Integrator", "x");
    d.connect("p.y", "x.u");
    expect_runs_to_the_end(d, 30.0, "pulse");
  }
  {  // PWM: a fast carrier against a slow reference, compared (zero crossings, varying gaps).
    Diagram d;
    d.add("Sine", "carrier", {{"frequency", 20.0}});
    d.add("Sine", "reference", {{"frequency", 0.3}, {"amplitude", 0.9}});
    d.add("RelationalOperator", "pwm", {{"operator", ">"}});
    d.add("Integrator", "x");
    d.connect("reference.y", "pwm.u1");
    d.connect("carrier.y", "pwm.u2");
    d.connect("pwm.y", "x.u");
    expect_runs_to_the_end(d, 40.0, "PWM");
  }
  {  // Sample hits of a zero-order hold (time events) and a discrete PID.
    Diagram d;
    d.add("Sine", "s");
    d.add("ZeroOrderHold", "zoh", {{"sample_time", 0.01}});
    d.add("Integrator", "x");
    d.connect("s.y", "zoh.u");
    d.connect("zoh.y", "x.u");
    expect_runs_to_the_end(d, 10.0, "sample hits", 0);  // (sample hits are not recorded)
  }
  {  // A chirp's crossings, sin(t^2): gaps that shrink, ever more slowly.
    Diagram d;
    d.add("Clock", "clock");
    d.add("Fcn", "chirp", {{"expr", "sin(u^2)"}});
    d.add("HitCrossing", "hit");
    d.connect("clock.y", "chirp.u");
    d.connect("chirp.y", "hit.u");
    SimOptions o;
    o.t_end = 40.0;
    o.max_step = 0.01;
    const Result r = simulate(d, o);
    EXPECT_GT(r.at("hit.count", 40.0), 400.0);  // (40^2 / pi = 509 crossings)
  }
  {  // A damped oscillator's crossings: constant gaps while the amplitude decays.
    Diagram d;
    d.add("TransferFunction", "osc",
          {{"num", std::vector<double>{1.0}}, {"den", std::vector<double>{1.0, 0.2, 1.0}}});
    d.add("Step", "kick", {{"time", 0.0}, {"initial", 0.0}, {"final", 0.0}});
    d.add("HitCrossing", "hit");
    d.connect("kick.y", "osc.u");
    d.connect("osc.y", "hit.u");
    SimOptions o;
    o.t_end = 100.0;
    o.x0 = {{"osc", {1.0, 0.0}}};
    EXPECT_NO_THROW(simulate(d, o));
  }
}

TEST(Zeno, SettingsAreChecked) {
  const DiagramFile f = ball_file("bouncing_ball.json");
  SimOptions o = f.options;
  o.zeno_events = 3;
  EXPECT_THROW_MSG(simulate(f.diagram, o), ParamError, "zeno_events", "at least 4");
  o.zeno_events = 6;
  o.zeno_max_ratio = 1.0;
  EXPECT_THROW_MSG(simulate(f.diagram, o), ParamError, "zeno_max_ratio");
  o.zeno_max_ratio = 0.99;
  o.zeno_shrink = 0.0;
  EXPECT_THROW_MSG(simulate(f.diagram, o), ParamError, "zeno_shrink");
}

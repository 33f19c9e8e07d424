// Algebraic loops: refused by default, solved with algebraic_loops = "solve" (torn, a Newton
// iteration at every evaluation) in linear, nonlinear, vector and subsystem loops, feeding an
// integrator (with its Jacobian), and a loop without a solution stopping the run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <utility>

#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/ensemble/ensemble.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/linearize.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

ModelOptions solving() {
  ModelOptions o;
  o.algebraic_loops = AlgebraicLoops::Solve;
  return o;
}

// Connections, (from, to) each.
void wire(Diagram& d, std::initializer_list<std::pair<const char*, const char*>> links) {
  for (const auto& [from, to] : links) d.connect(from, to);
}

SimOptions solve_options(double t_end, double output_step) {
  SimOptions o = tight_options(t_end, output_step);
  o.algebraic_loops = AlgebraicLoops::Solve;
  return o;
}

// y = u - k y, named `prefix`sum and `prefix`k, u a sine.
void add_linear_loop(Diagram& d, const std::string& prefix, double k) {
  d.add("Sine", prefix + "u", {{"amplitude", 1.5}, {"frequency", 2.0}, {"bias", 0.25}});
  d.add("Sum", prefix + "sum", {{"signs", "+-"}});
  d.add("Gain", prefix + "k", {{"k", k}});
  d.connect(prefix + "u.y", prefix + "sum.u1");
  d.connect(prefix + "sum.y", prefix + "k.u");
  d.connect(prefix + "k.y", prefix + "sum.u2");
}

// A measured accuracy, for the test report (--gtest_output=xml).
void record(const char* key, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  testing::Test::RecordProperty(key, text);
}

// The largest |y - u / (1 + k)| / (1 + |y|) over a run's samples.
double linear_loop_error(const Result& r, const std::string& prefix, double k) {
  const auto u = r.column(prefix + "u.y");
  const auto y = r.column(prefix + "sum.y");
  double worst = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i)
    worst = std::max(worst, std::fabs(y[i] - u[i] / (1 + k)) / (1 + std::fabs(y[i])));
  return worst;
}

}  // namespace

TEST(AlgebraicLoop, RefusedByDefaultWithTodaysMessage) {
  Diagram d;
  add_linear_loop(d, "", 2.0);
  EXPECT_THROW_MSG(Model{d}, DiagramError,
                   "algebraic loop: ", "k.y -> sum.u2 -> sum.y -> k.u -> k.y");
  // Compiled to solve, but run with the default setting: the same error.
  const Model m(d, solving());
  EXPECT_THROW_MSG(simulate(m, tight_options(1.0, 0.1)), DiagramError, "algebraic loop: ");
  EXPECT_THROW_MSG(simulate(d, tight_options(1.0, 0.1)), DiagramError, "algebraic loop: ");
}

TEST(AlgebraicLoop, LinearLoopSolvedExactly) {
  Diagram d;
  add_linear_loop(d, "", 2.0);
  const Model m(d, solving());
  ASSERT_EQ(m.loops().size(), 1u);
  EXPECT_EQ(m.loops()[0].tears.size(), 1u);
  EXPECT_NE(m.loops()[0].path.find("k.y"), std::string::npos);
  const Result r = simulate(d, solve_options(5.0, 0.01));
  ASSERT_GT(r.t.size(), 400u);
  const double err = linear_loop_error(r, "", 2.0);
  EXPECT_LE(err, 1e-10);
  record("linear_loop_max_relative_error", err);
}

TEST(AlgebraicLoop, NonlinearLoopMatchesNewton) {
  // y = u - y^3 (Polynomial -x^3): y + y^3 = u, one real root.
  Diagram d;
  d.add("Sine", "u", {{"amplitude", 3.0}, {"frequency", 1.0}});
  d.add("Polynomial", "cube", {{"coeffs", {-1.0, 0.0, 0.0, 0.0}}});
  d.add("Sum", "sum", {{"signs", "++"}});
  wire(d, {{"u.y", "sum.u1"}, {"cube.y", "sum.u2"}, {"sum.y", "cube.x"}});
  const Result r = simulate(d, solve_options(6.0, 0.01));
  const auto u = r.column("u.y");
  const auto y = r.column("sum.y");
  double worst = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    double z = 0.0;  // Newton on z + z^3 - u
    for (int it = 0; it < 100; ++it) z -= (z + z * z * z - u[i]) / (1 + 3 * z * z);
    worst = std::max(worst, std::fabs(y[i] - z) / (1 + std::fabs(z)));
  }
  EXPECT_LE(worst, 1e-10);
  record("nonlinear_loop_max_relative_error", worst);
}

TEST(AlgebraicLoop, LoopFeedingAnIntegratorMatchesClosedFormAndJacobian) {
  // y = u - k y - x, x' = y: x' = (u - x) / (1 + k), a lag with tau = 1 + k.
  const double k = 2.0, tau = 1 + k;
  Diagram d;
  d.add("Step", "u", {{"time", 0.0}});
  d.add("Sum", "sum", {{"signs", "+--"}});
  d.add("Gain", "k", {{"k", k}});
  d.add("Integrator", "x");
  wire(d, {{"u.y", "sum.u1"},
           {"k.y", "sum.u2"},
           {"x.y", "sum.u3"},
           {"sum.y", "k.u"},
           {"sum.y", "x.u"}});
  const Model m(d, solving());
  const SimOptions o = solve_options(6.0, 0.05);
  const Result r = simulate(m, o);
  const auto x = r.column("x.y");
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    worst = std::max(worst, std::fabs(x[i] - (1 - std::exp(-r.t[i] / tau))));
  EXPECT_LE(worst, 1e-8);
  record("integrated_loop_max_error", worst);
  const JacobianAt J = jacobian_at(m, run_until(o, 1.3));
  ASSERT_EQ(J.n, 1);
  EXPECT_NEAR(J.assembled[0], -1 / tau, 1e-12);
  expect_matches(J, 1e-7, "loop into an integrator");
  // Linearised from u to the loop's signal: D = 1 / (1 + k).
  LinearizeOptions at_start;
  at_start.at_start = true;
  const LinearModel lm = linearize(m, {"u.y"}, {"sum.y"}, o, at_start);
  ASSERT_EQ(lm.D.size(), 1u);
  EXPECT_NEAR(lm.D[0], 1 / tau, 1e-9);
  EXPECT_NEAR(lm.A[0], -1 / tau, 1e-9);
}

TEST(AlgebraicLoop, LoopThroughASubsystem) {
  Diagram inner;  // the loop's gain, behind a subsystem's ports
  inner.add("Inport", "in");
  inner.add("Gain", "k", {{"k", 4.0}});
  inner.add("Outport", "out");
  wire(inner, {{"in.y", "k.u"}, {"k.y", "out.u"}});
  Diagram d;
  d.add("Sine", "u", {{"amplitude", 1.5}, {"frequency", 2.0}, {"bias", 0.25}});
  d.add("Sum", "sum", {{"signs", "+-"}});
  d.add_subsystem("g", inner);
  wire(d, {{"u.y", "sum.u1"}, {"sum.y", "g.in"}, {"g.out", "sum.u2"}});
  EXPECT_THROW_MSG(Model{d}, DiagramError, "algebraic loop: ", "g/k.y");
  const Result r = simulate(d, solve_options(3.0, 0.01));
  EXPECT_LE(linear_loop_error(r, "", 4.0), 1e-10);
}

TEST(AlgebraicLoop, TwoIndependentLoops) {
  Diagram d;
  add_linear_loop(d, "a_", 2.0);
  add_linear_loop(d, "b_", 0.5);
  const Model m(d, solving());
  EXPECT_EQ(m.loops().size(), 2u);
  const Result r = simulate(m, solve_options(3.0, 0.01));
  EXPECT_LE(linear_loop_error(r, "a_", 2.0), 1e-10);
  EXPECT_LE(linear_loop_error(r, "b_", 0.5), 1e-10);
}

TEST(AlgebraicLoop, VectorTearSignal) {
  // y = u - K y with y of width 2: y = (I + K)^-1 u.
  Diagram d;
  d.add("Sine", "u1", {{"amplitude", 1.0}, {"frequency", 1.0}});
  d.add("Step", "u2", {{"time", 0.5}, {"initial", -1.0}, {"final", 2.0}});
  d.add("Mux", "mux");
  d.add("Sum", "sum", {{"signs", "+-"}, {"width", 2}});
  d.add("Gain", "K", {{"k", {{1.0, 0.5}, {-0.25, 2.0}}}});
  wire(d, {{"u1.y", "mux.u1"},
           {"u2.y", "mux.u2"},
           {"mux.y", "sum.u1"},
           {"sum.y", "K.u"},
           {"K.y", "sum.u2"}});
  const Model m(d, solving());
  ASSERT_EQ(m.loops().size(), 1u);
  const Result r = simulate(m, solve_options(2.0, 0.01));
  const auto y1 = r.column("sum.y", 0);
  const auto y2 = r.column("sum.y", 1);
  const auto a = r.column("u1.y");
  const auto b = r.column("u2.y");
  // (I + K) = [[2, 0.5], [-0.25, 3]], determinant 6.125.
  double worst = 0.0;
  for (std::size_t i = 0; i < y1.size(); ++i) {
    const double e1 = (3 * a[i] - 0.5 * b[i]) / 6.125, e2 = (0.25 * a[i] + 2 * b[i]) / 6.125;
    worst = std::max({worst, std::fabs(y1[i] - e1), std::fabs(y2[i] - e2)});
  }
  EXPECT_LE(worst, 1e-10);
  record("vector_loop_max_error", worst);
}

TEST(AlgebraicLoop, LoopWithoutSolutionStopsTheRunKeepingItsResult) {
  // y = y^2 + u: real roots while u <= 1/4; u ramps from 0, so the loop fails near t = 0.25.
  Diagram d;
  d.add("Ramp", "u", {{"slope", 1.0}});
  d.add("Polynomial", "sq", {{"coeffs", {1.0, 0.0, 0.0}}});
  d.add("Sum", "sum", {{"signs", "++"}});
  d.add("Integrator", "x");  // something to integrate
  wire(d, {{"sq.y", "sum.u1"}, {"u.y", "sum.u2"}, {"sum.y", "sq.x"}, {"sum.y", "x.u"}});
  try {
    simulate(d, solve_options(1.0, 0.01));
    ADD_FAILURE() << "expected a SolverError";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("algebraic loop through "), std::string::npos) << what;
    EXPECT_NE(what.find("sq.y -> sum.u1"), std::string::npos) << what;
    EXPECT_NE(what.find("did not converge at t = "), std::string::npos) << what;
    ASSERT_TRUE(e.partial_result());
    ASSERT_FALSE(e.partial_result()->t.empty());
    EXPECT_GT(e.partial_result()->t.back(), 0.2);
    EXPECT_LT(e.time(), 0.3);
    record("no_solution_failed_at_t", e.time());
  }
}

TEST(AlgebraicLoop, NonlinearLoopOverTwoStatesHasTheCentralDifferenceJacobian) {
  // y = u - x2 y - x1 (a Product in the loop): y = (u - x1) / (1 + x2); x1' = y, x2' = 1 - x2.
  Diagram d;
  d.add("Sine", "u", {{"amplitude", 2.0}, {"frequency", 1.5}, {"bias", 1.0}});
  d.add("Product", "p");
  d.add("Sum", "sum", {{"signs", "+--"}});
  d.add("Integrator", "x1");
  d.add("Integrator", "x2", {{"x0", {0.5}}});
  d.add("Constant", "one");
  d.add("Sum", "e2", {{"signs", "+-"}});
  wire(d, {{"u.y", "sum.u1"},
           {"p.y", "sum.u2"},
           {"x1.y", "sum.u3"},
           {"x2.y", "p.u1"},
           {"sum.y", "p.u2"},
           {"sum.y", "x1.u"},
           {"one.y", "e2.u1"},
           {"x2.y", "e2.u2"},
           {"e2.y", "x2.u"}});
  const Model m(d, solving());
  const SimOptions o = solve_options(4.0, 0.1);
  for (double t : {0.4, 1.7, 3.9}) {
    const JacobianAt J = jacobian_at(m, run_until(o, t));
    ASSERT_EQ(J.n, 2);
    expect_matches(J, 1e-7, "loop through a product at t = " + std::to_string(t));
  }
  // Every linear solver over that pattern, and CVODE's own difference quotients, agree.
  const double x1 = simulate(m, o).column("x1.y").back();
  for (LinearSolver ls : {LinearSolver::Dense, LinearSolver::Band, LinearSolver::Sparse}) {
    SimOptions other = o;
    other.linear_solver = ls;
    EXPECT_NEAR(simulate(m, other).column("x1.y").back(), x1, 1e-8);
  }
  SimOptions dq = o;
  dq.jacobian = JacobianMethod::DifferenceQuotient;
  EXPECT_NEAR(simulate(m, dq).column("x1.y").back(), x1, 1e-8);
}

namespace {

// A document: y = u - 4 y with a unit step u, loops solved: y = 0.2.
Json loop_document() {
  return Json::parse(R"({
    "version": 1,
    "blocks": [
      {"name": "u", "type": "Step", "params": {"time": 0}},
      {"name": "sum", "type": "Sum", "params": {"signs": "+-"}},
      {"name": "k", "type": "Gain", "params": {"k": 4}}
    ],
    "connections": [["u.y", "sum.u1"], ["sum.y", "k.u"], ["k.y", "sum.u2"]],
    "simulation": {"t_end": 1, "output_step": 0.1, "algebraic_loops": "solve"}
  })");
}

}  // namespace

TEST(AlgebraicLoop, SettingOfADiagramFile) {
  const Json doc = loop_document();
  const DiagramFile f = load_diagram_json(doc, "<loop>", ".");
  ASSERT_TRUE(f.model);
  EXPECT_EQ(f.model->loops().size(), 1u);
  const Result r = simulate(*f.model, f.options);
  for (double y : r.column("sum.y")) EXPECT_NEAR(y, 0.2, 1e-14);
  EXPECT_EQ(sim_options_to_json(f.options).at("algebraic_loops"), "solve");  // saved again
  Json plain = doc;
  plain["simulation"].erase("algebraic_loops");
  EXPECT_THROW_MSG(load_diagram_json(plain, "<loop>", "."), DiagramError,
                   "algebraic loop: ", "k.y -> sum.u2");
}

TEST(AlgebraicLoop, LongLoopCompilesWithoutRecursion) {
  // y = u - y through 20,000 unit gains: one loop, one tear, y = u / 2.
  const int n = 20000;
  Diagram d;
  d.add("Step", "u", {{"time", 0.0}});
  d.add("Sum", "sum", {{"signs", "+-"}});
  d.connect("u.y", "sum.u1");
  std::string prev = "sum.y";
  for (int i = 0; i < n; ++i) {
    const std::string g = "g" + std::to_string(i);
    d.add("Gain", g, {{"k", 1.0}});
    d.connect(prev, g + ".u");
    prev = g + ".y";
  }
  d.connect(prev, "sum.u2");
  const Model m(d, solving());
  ASSERT_EQ(m.loops().size(), 1u);
  EXPECT_EQ(m.loops()[0].size, n + 1);
  EXPECT_EQ(m.loops()[0].tears.size(), 1u);
  SimOptions o = solve_options(1.0, 0.5);
  o.log = {"sum.y"};
  const Result r = simulate(m, o);
  for (double y : r.column("sum.y")) EXPECT_NEAR(y, 0.5, 1e-12);
}

TEST(AlgebraicLoop, NaNInALoopIsReportedAsSuch) {
  // y = 0 / y: every guess gives NaN (0 / 0 at the start).
  Diagram d;
  d.add("Constant", "c", {{"value", {0.0}}});
  d.add("Product", "p", {{"ops", "*/"}});
  d.add("Integrator", "x");
  wire(d, {{"c.y", "p.u1"}, {"p.y", "p.u2"}, {"p.y", "x.u"}});
  EXPECT_THROW_MSG(simulate(d, solve_options(1.0, 0.1)), SolverError, "output \"y\"",
                   "in the algebraic loop through p.y -> p.u2 -> p.y", "NaN");
}

TEST(AlgebraicLoop, EnsembleSweepsAGainInALoop) {
  const DiagramFile f = load_diagram_json(loop_document(), "<loop>", ".");
  CaseTable cases;
  cases.names = {"k.k"};
  cases.rows = {{1.0}, {3.0}, {9.0}};
  EnsembleSpec spec;
  spec.finals = {"sum.y"};
  spec.jobs = 2;
  const EnsembleResult r = run_ensemble(f, cases, spec);
  ASSERT_EQ(r.count(CaseStatus::Ok), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(r.finals[i], 1 / (1 + cases.rows[i][0].get<double>()), 1e-14);
}

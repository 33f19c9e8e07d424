// The assembled Jacobian (blocksim/jacobian.hpp) against central differences of the whole
// right-hand side: on every shipped diagram and on random diagrams, at points inside a run. Also
// the structure: the composed pattern holds every nonzero, the colouring is valid and small.
#include "blocksim/jacobian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <thread>

#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/simulator.hpp"
#include "run_cache.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Jacobian, AssembledMatchesCentralDifferencesOnEveryShippedDiagram) {
  const auto files = shipped_diagrams();
  ASSERT_GE(files.size(), 10u);
  for (const auto& path : files) {
    const DiagramFile f = load_diagram_file(path);
    const Model m(f.diagram);
    if (m.num_states() == 0) continue;
    const double t0 = f.options.t_start, t1 = f.options.t_end;
    // Not at the start: E4's pressure map starts on its clamp's kink, where no derivative exists.
    for (double frac : {0.13, 0.37, 1.0}) {
      const double t = t0 + frac * (t1 - t0);
      const JacobianAt J = jacobian_at(m, run_until(f.options, t));
      std::ostringstream where;
      where << path << " at t = " << t;
      expect_matches(J, 1e-5, where.str());
      EXPECT_EQ(J.numeric_blocks, 0) << where.str() << ": every built-in block gives its partials";
    }
  }
}

namespace {

// A random diagram of scalar blocks: sources, then blocks fed by earlier outputs; the inputs of
// blocks without direct feedthrough (integrators, strictly proper systems) may also come from
// later blocks, which closes loops without making algebraic ones.
Diagram random_diagram(std::mt19937& rng, int size) {
  std::uniform_real_distribution<double> U(-2.0, 2.0), P(0.3, 3.0);
  Diagram d;
  std::vector<std::string> outs;
  std::vector<std::pair<std::string, bool>> pending;  // (input, may close a loop)
  d.add("Sine", "src0", {{"amplitude", P(rng)}, {"frequency", P(rng)}, {"bias", U(rng)}});
  d.add("Step", "src1", {{"time", 0.0}, {"final", U(rng)}});
  outs = {"src0.y", "src1.y"};
  for (int k = 0; k < size; ++k) {
    const std::string name = "b" + std::to_string(k);
    std::vector<std::string> inputs;
    bool loop_ok = false;
    switch (rng() % 12) {
      case 0:
        d.add("Gain", name, {{"k", U(rng)}});
        inputs = {"u"};
        break;
      case 1:
        d.add("Sum", name, {{"signs", "+-"}});
        inputs = {"u1", "u2"};
        break;
      case 2:
        d.add("Product", name, {{"ops", "**"}});
        inputs = {"u1", "u2"};
        break;
      case 3:
        d.add("TransferFunction", name, {{"num", {P(rng)}}, {"den", {1.0, P(rng), P(rng)}}});
        inputs = {"u"};
        loop_ok = true;
        break;
      case 4:
        d.add("TransferFunction", name, {{"num", {U(rng), P(rng)}}, {"den", {1.0, P(rng)}}});
        inputs = {"u"};  // proper: feedthrough
        break;
      case 5:
        d.add("Integrator", name, {{"x0", {U(rng)}}});
        inputs = {"u"};
        loop_ok = true;
        break;
      case 6:
        d.add("Saturation", name, {{"lower", -P(rng)}, {"upper", P(rng)}});
        inputs = {"u"};
        break;
      case 7:
        d.add("PID", name, {{"kp", P(rng)}, {"ki", P(rng)}, {"kd", 0.1 * P(rng)}});
        inputs = {"r", "y"};
        break;
      case 8:
        d.add("Polynomial", name, {{"coeffs", {U(rng), U(rng), U(rng)}}});
        inputs = {"x"};
        break;
      case 9:
        d.add("StateSpace", name,
              {{"A", {{-P(rng), U(rng)}, {U(rng), -P(rng)}}},
               {"B", {{U(rng)}, {U(rng)}}},
               {"C", {{U(rng), U(rng)}}},
               {"D", {{U(rng)}}}});
        inputs = {"u"};
        break;
      case 10:
        d.add("QuadraticMap", name, {});
        inputs = {"x"};
        break;
      default:
        d.add("Abs", name, {});
        inputs = {"u"};
        break;
    }
    for (const auto& in : inputs) {
      if (loop_ok && rng() % 2 == 0) {
        pending.push_back({name + "." + in, true});
      } else {
        d.connect(outs[rng() % outs.size()], name + "." + in);
      }
    }
    outs.push_back(d.entry(name).block->outputs().size() == 1
                       ? name + "." + d.entry(name).block->outputs()[0].name
                       : name + ".y");
  }
  for (const auto& p : pending) d.connect(outs[rng() % outs.size()], p.first);
  return d;
}

}  // namespace

TEST(Jacobian, AssembledMatchesCentralDifferencesOnRandomDiagrams) {
  std::mt19937 rng(20261216);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Diagram d = random_diagram(rng, 4 + trial % 12);
    const Model m(d);
    if (m.num_states() == 0) continue;
    SimOptions o;
    o.rtol = 1e-8;
    o.atol = 1e-10;
    o.max_step = 0.05;
    for (double t : {0.05, 0.4}) {
      JacobianAt J;
      try {
        J = jacobian_at(m, run_until(o, t));
      } catch (const SolverError&) {
        continue;  // a random loop may blow up; the point is the Jacobian where it does not
      }
      bool finite = true;
      for (double v : J.central) finite = finite && std::isfinite(v) && std::fabs(v) < 1e8;
      if (!finite) continue;
      expect_matches(J, 1e-5, "random diagram " + std::to_string(trial));
      ++checked;
    }
  }
  EXPECT_GE(checked, 60);
}

TEST(Jacobian, ColouringOfAChainNeedsTwoDirectionsAndLoopsSideBySideTheirSize) {
  Diagram chain;
  chain.add("Step", "u", {{"time", 0.0}});
  std::string prev = "u.y";
  for (int k = 0; k < 50; ++k) {
    const std::string name = "lag" + std::to_string(k);
    chain.add("TransferFunction", name, {{"num", {1.0}}, {"den", {0.1, 1.0}}});
    chain.connect(prev, name + ".u");
    prev = name + ".y";
  }
  SimOptions o;
  const JacobianAt J = jacobian_at(Model(chain), run_until(o, 0.5));
  EXPECT_EQ(J.colours, 2);
  int nnz = 0;
  for (char c : J.structural) nnz += c;
  EXPECT_EQ(nnz, 50 + 49);  // the diagonal and the subdiagonal: nothing more
  expect_matches(J, 1e-6, "chain");
}

TEST(Jacobian, APluginBlockWithoutPartialsIsDifferentiatedNumerically) {
  load_plugin(TEST_GOOD_PLUGIN);  // TestDoubler, y = 2 u, declares no Jacobian
  Diagram d;
  d.add("Sine", "src", {{"frequency", 3.0}});
  d.add("Sum", "err", {{"signs", "+-"}});
  d.add("TestDoubler", "twice");
  d.add("TransferFunction", "plant", {{"num", {1.0}}, {"den", {1.0, 0.5, 1.0}}});
  d.connect("src.y", "err.u1");
  d.connect("plant.y", "err.u2");
  d.connect("err.y", "twice.u");
  d.connect("twice.y", "plant.u");
  SimOptions o;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  const Model m(d);
  const JacobianAt J = jacobian_at(m, run_until(o, 1.3));
  EXPECT_GE(J.numeric_blocks, 1);
  expect_matches(J, 1e-6, "plugin loop");
  // The closed loop x'' + 0.5 x' + x = 2 (sin 3t - x): both Jacobians give the same run.
  o.output_step = 0.01;
  o.t_end = 5;
  const Result a = simulate(m, o);
  o.jacobian = JacobianMethod::DifferenceQuotient;
  const Result b = simulate(m, o);
  ASSERT_EQ(a.t.size(), b.t.size());
  for (std::size_t i = 0; i < a.t.size(); ++i)
    EXPECT_NEAR(a.column("plant.y")[i], b.column("plant.y")[i], 1e-7);
}

// The Jacobian's structure is built by a model's first run and shared by the later ones
// (core/src/run_cache.hpp), also when runs start on several threads at once; a model with
// swapped blocks starts its own.
TEST(Jacobian, TheStructureIsBuiltOncePerModelAndSharedByRunsOnSeveralThreads) {
  Diagram d;
  d.add("Step", "u", {{"time", 0.1}});
  std::string prev = "u.y";
  for (int k = 0; k < 300; ++k) {
    const std::string name = "lag" + std::to_string(k);
    d.add("TransferFunction", name, {{"num", {1.0}}, {"den", {0.05, 1.0}}});
    d.connect(prev, name + ".u");
    prev = name + ".y";
  }
  const Model m(d);
  SimOptions o;
  o.t_end = 2;
  o.log = {"lag299.y"};
  sim::RunCache& cache = m.run_cache();
  EXPECT_FALSE(cache.jacobian[0]);
  std::vector<Result> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results) threads.emplace_back([&] { r = simulate(m, o); });
  for (auto& t : threads) t.join();
  const auto built = cache.jacobian[0];
  ASSERT_TRUE(built);
  const Result serial = simulate(m, o);
  EXPECT_EQ(cache.jacobian[0], built) << "a later run reuses it";
  for (const Result& r : results) {
    EXPECT_EQ(r.stats.steps, serial.stats.steps);
    EXPECT_EQ(r.column("lag299.y"), serial.column("lag299.y"));
  }
  EXPECT_EQ(serial.linear_solver, "band (upper 0, lower 1)");
  // A model with a block swapped (same interface, another time constant) has its own.
  const auto swapped = m.with_blocks(
      {{m.find_block("lag7"),
        default_registry().get("TransferFunction").create({{"num", {1.0}}, {"den", {0.5, 1.0}}})}});
  ASSERT_TRUE(swapped);
  EXPECT_FALSE(swapped->run_cache().jacobian[0]);
  const Result other = simulate(*swapped, o);
  EXPECT_NE(swapped->run_cache().jacobian[0], built);
  EXPECT_NE(other.column("lag299.y"), serial.column("lag299.y"));
}

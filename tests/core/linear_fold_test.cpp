// The right-hand side with linear blocks folded into their readers (core/src/model_fold.cpp)
// against the same model evaluated block by block: every connection of a linear diagram is
// routed through a non-linear identity block, which keeps every linear output in the buffer
// (nothing folds across it). Both runs must agree to the solver's tolerance, on random linear
// diagrams, on a fan-in past the fold's term limit, and where a non-linear block reads a linear
// output; a non-finite value inside a folded chain is still reported at the block that made it.
// The root function folds the same way (zero-crossing blocks read linear chains), and the folded
// schedules are reordered by level: random diagrams mixing linear and switching blocks must
// give the same events and signals as block-by-block evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

namespace blocksim {
namespace {

// y = u, exact partials, but not declared linear: the engine must compute its input.
class Identity : public Block {
 public:
  explicit Identity(int width) {
    add_input("u", width);
    add_output("y", width);
    declare_diagonal(Of::output(0), Wrt::input(0), width);
    provide_partials();
    declare_no_time_events();
  }
  void calc_output(const Context& ctx, int, double* y) const override {
    const double* u = ctx.input(0);
    for (int k = 0; k < outputs()[0].width; ++k) y[k] = u[k];
  }
  void calc_partials(const Context&, double* values) const override {
    for (int k = 0; k < outputs()[0].width; ++k) values[k] = 1.0;
  }
};

// Builds the same diagram twice: plain, and with every connection through an Identity.
struct Twin {
  Diagram plain, unfolded;
  int identities = 0;
  void add(const std::string& type, const std::string& name, const Json& params = {}) {
    plain.add(type, name, params);
    unfolded.add(type, name, params);
  }
  void connect(const std::string& from, const std::string& to, int width = 1) {
    plain.connect(from, to);
    const std::string id = "id" + std::to_string(identities++);
    unfolded.add_block(id, std::make_shared<Identity>(width), "Identity");
    unfolded.connect(from, id + ".u");
    unfolded.connect(id + ".y", to);
  }
};

SimOptions tight_20_samples(double t_end) {
  SimOptions o = tight_options(t_end, t_end / 20, 1e-10, 1e-12);
  return o;
}

void expect_same_run(const Twin& twin, const std::vector<std::string>& signals, double t_end,
                     double tol, const std::string& where) {
  SimOptions o = tight_20_samples(t_end);
  o.log = signals;
  const Result a = simulate(twin.plain, o);
  const Result b = simulate(twin.unfolded, o);
  ASSERT_EQ(a.t.size(), b.t.size()) << where;
  for (const auto& s : signals) {
    const auto ya = a.column(s), yb = b.column(s);
    for (std::size_t i = 0; i < ya.size(); ++i) {
      const double scale = 1.0 + std::fabs(yb[i]);
      ASSERT_NEAR(ya[i], yb[i], tol * scale) << where << ": " << s << " at t = " << a.t[i];
    }
  }
}

// Wires a random diagram's blocks as they are added: each input from a random earlier output,
// or (for a block with states) later, from any output: a loop through its states.
struct RandomWiring {
  explicit RandomWiring(std::mt19937& r) : rng(r) {}
  void wire(const std::string& name, const std::vector<std::string>& inputs, bool may_close_loop) {
    for (const auto& in : inputs) {
      if (may_close_loop && rng() % 2 == 0)
        pending.push_back(name + "." + in);
      else
        twin.connect(outs[rng() % outs.size()], name + "." + in);
    }
    outs.push_back(name + "." + twin.plain.entry(name).block->outputs()[0].name);
  }
  Twin finish() {
    for (const auto& p : pending) twin.connect(outs[rng() % outs.size()], p);
    return twin;
  }
  std::mt19937& rng;
  Twin twin;
  std::vector<std::string> outs = {"src.y"};  // the source is added first
  std::vector<std::string> pending;
};

// A random linear diagram: a step into gains, sums, lags, integrators, state-space and PID
// blocks wired at random, with feedback through the blocks that have states.
Twin random_linear(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.5, 2.0);
  RandomWiring w(rng);
  Twin& t = w.twin;
  t.add("Step", "src", {{"time", 0.1}});
  for (int i = 0; i < n; ++i) {
    const std::string name = "b" + std::to_string(i);
    std::vector<std::string> inputs;
    bool may_close_loop = false;
    switch (rng() % 6) {
      case 0:
        t.add("Gain", name, {{"k", U(rng)}});
        inputs = {"u"};
        break;
      case 1:
        t.add("Sum", name, {{"signs", "+-+"}});
        inputs = {"u1", "u2", "u3"};
        break;
      case 2:
        t.add("TransferFunction", name, {{"num", {P(rng)}}, {"den", {1.0, P(rng), P(rng)}}});
        inputs = {"u"};
        may_close_loop = true;
        break;
      case 3:
        t.add("Integrator", name, {{"x0", {U(rng)}}});
        inputs = {"u"};
        may_close_loop = true;
        break;
      case 4:
        t.add("StateSpace", name,
              {{"A", {{-P(rng), U(rng)}, {U(rng), -P(rng)}}},
               {"B", {{U(rng)}, {U(rng)}}},
               {"C", {{U(rng), U(rng)}}},
               {"D", {{U(rng)}}}});
        inputs = {"u"};
        break;
      default:
        t.add("PID", name, {{"kp", P(rng)}, {"ki", P(rng)}});
        inputs = {"r", "y"};
        break;
    }
    w.wire(name, inputs, may_close_loop);
  }
  return w.finish();
}

TEST(LinearFold, RandomLinearDiagramsAgreeWithBlockByBlockEvaluation) {
  std::mt19937 rng(20261217);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Twin t = random_linear(rng, 3 + trial % 10);
    std::vector<std::string> logged;
    for (const auto& e : t.plain.entries())
      logged.push_back(e.name + "." + e.block->outputs()[0].name);
    try {
      expect_same_run(t, logged, 2.0, 1e-6, "random linear diagram " + std::to_string(trial));
    } catch (const SolverError&) {
      continue;  // an unstable random loop may blow up in both; the point is where it does not
    }
    ++compared;
  }
  EXPECT_GE(compared, 30);
}

TEST(LinearFold, AFanInBeyondTheTermLimitIsComputedOnceAndStillAgrees) {
  // 24 integrators x_i' = -x_i + s/24, s = sum of 24 gains of the states: the folded sum of s
  // has 24 terms (more than the 16 a folded sum may hold), so s is computed and its readers
  // see one term.
  Twin t;
  const int n = 24;
  t.add("Sum", "s", {{"signs", std::string(n, '+')}});
  t.add("Gain", "avg", {{"k", 1.0 / n}});
  t.connect("s.y", "avg.u");
  for (int i = 0; i < n; ++i) {
    const std::string x = "x" + std::to_string(i), g = "g" + std::to_string(i),
                      d = "d" + std::to_string(i);
    t.add("Integrator", x, {{"x0", {1.0 + i}}});
    t.add("Gain", g, {{"k", 0.5 + 0.01 * i}});
    t.add("Sum", d, {{"signs", "+-"}});
    t.connect(x + ".y", g + ".u");
    t.connect(g + ".y", "s.u" + std::to_string(i + 1));
    t.connect("avg.y", d + ".u1");
    t.connect(x + ".y", d + ".u2");
    t.connect(d + ".y", x + ".u");
  }
  expect_same_run(t, {"x0.y", "x23.y", "avg.y"}, 3.0, 1e-7, "fan-in");
  // The folded right-hand side (central differences) against the assembled Jacobian.
  const SimOptions o = tight_20_samples(0.5);
  const Model m(t.plain);
  expect_matches(jacobian_at(m, run_until(o, 0.5)), 1e-6, "fan-in");
}

TEST(LinearFold, ANonLinearReaderInsideALinearChainSeesItsInput) {
  // t -> gain 3 -> saturation [-1, 2] -> gain 0.5 -> integrator: the saturation reads the first
  // gain's output, which must be computed at every evaluation although everything around it
  // folds. x = 0.5 * integral of min(3 s, 2) ds = t - 1/3 for t >= 2/3.
  Diagram d;
  d.add("Clock", "t");
  d.add("Gain", "k", {{"k", 3.0}});
  d.add("Saturation", "sat", {{"lower", -1.0}, {"upper", 2.0}});
  d.add("Gain", "h", {{"k", 0.5}});
  d.add("Integrator", "x");
  d.connect("t.y", "k.u");
  d.connect("k.y", "sat.u");
  d.connect("sat.y", "h.u");
  d.connect("h.y", "x.u");
  SimOptions o = tight_20_samples(2.0);
  o.log = {"x.y"};
  const Result r = simulate(d, o);
  EXPECT_NEAR(r.at("x.y", 0.6), 0.75 * 0.36, 1e-9);  // 0.75 t^2 before the limit
  EXPECT_NEAR(r.column("x.y").back(), 2.0 - 1.0 / 3.0, 1e-9);
}

TEST(LinearFold, WideBlocksFoldInTimeLinearInTheirWidth) {
  // x' = 2 x for 200,000 states through one Gain: folding walks each block's terms once (it
  // once scanned all of a block's terms for each of its rows: 4e10 steps here).
  const int n = 200000;
  Diagram d;
  d.add("Integrator", "x", {{"x0", std::vector<double>(n, 1.0)}});
  d.add("Gain", "k", {{"k", 2.0}, {"width", n}});
  d.connect("x.y", "k.u");
  d.connect("k.y", "x.u");
  SimOptions o = tight_20_samples(0.01);
  o.log = {"x.y"};
  const Result r = simulate(d, o);
  EXPECT_NEAR(r.series.at(0).data.back(), std::exp(0.02), 1e-8);
}

TEST(LinearFold, ANonFiniteValueInAFoldedChainNamesTheBlockThatMadeIt) {
  // A step to 1e308 at t = 0.5 into a gain of 10 (folded into the integrator's derivative):
  // the gain's output is infinite from then on, and the message names the gain.
  Diagram d;
  d.add("Step", "u", {{"time", 0.5}, {"final", 1e308}});
  d.add("Gain", "k", {{"k", 10.0}});
  d.add("Integrator", "x");
  d.connect("u.y", "k.u");
  d.connect("k.y", "x.u");
  SimOptions o;
  o.t_end = 1.0;
  o.log = {"x.y"};
  EXPECT_THROW_MSG(simulate(d, o), SolverError,
                   "block \"k\" (type Gain): output \"y\" is NaN or infinite at t = 0.5");
}

// A random diagram of linear blocks and switching ones (saturation, relay, abs, sign,
// min/max: most have zero crossings), with feedback through the lags and integrators.
Twin random_switching(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.5, 2.0);
  RandomWiring w(rng);
  Twin& t = w.twin;
  t.add("Sine", "src", {{"amplitude", 2.0}, {"frequency", 3.0}});
  for (int i = 0; i < n; ++i) {
    const std::string name = "b" + std::to_string(i);
    std::vector<std::string> inputs = {"u"};
    bool may_close_loop = false;
    switch (rng() % 8) {
      case 0:
        t.add("Gain", name, {{"k", U(rng)}});
        break;
      case 1:
        t.add("Sum", name, {{"signs", "+-"}});
        inputs = {"u1", "u2"};
        break;
      case 2:
        t.add("TransferFunction", name, {{"num", {P(rng)}}, {"den", {0.2, 1.0}}});
        may_close_loop = true;
        break;
      case 3:
        t.add("Saturation", name, {{"lower", -0.3}, {"upper", 0.4}});
        break;
      case 4:
        t.add("Relay", name, {{"on_point", 0.2}, {"off_point", -0.1}, {"off_value", -1.0}});
        break;
      case 5:
        t.add("Abs", name);
        break;
      case 6:
        t.add("MinMax", name, {{"function", "max"}, {"inputs", 2}});
        inputs = {"u1", "u2"};
        break;
      default:
        t.add("Integrator", name, {{"x0", {U(rng)}}});
        may_close_loop = true;
        break;
    }
    w.wire(name, inputs, may_close_loop);
  }
  return w.finish();
}

TEST(LinearFold, RandomSwitchingDiagramsGiveTheSameEventsAsBlockByBlockEvaluation) {
  std::mt19937 rng(20261222);
  int compared = 0, with_events = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Twin t = random_switching(rng, 4 + trial % 12);
    std::vector<std::string> logged;
    for (const auto& e : t.plain.entries())
      logged.push_back(e.name + "." + e.block->outputs()[0].name);
    const std::string where = "random switching diagram " + std::to_string(trial);
    SimOptions o = tight_20_samples(2.0);
    o.log = logged;
    Result a, b;
    try {
      a = simulate(t.plain, o);
      b = simulate(t.unfolded, o);
    } catch (const SolverError&) {
      continue;  // a random loop may chatter or blow up; the point is where it does not
    }
    ASSERT_EQ(a.stats.zero_crossings, b.stats.zero_crossings) << where;
    ASSERT_EQ(a.events.size(), b.events.size()) << where;
    for (std::size_t i = 0; i < a.events.size(); ++i) {
      EXPECT_EQ(a.events[i].block, b.events[i].block) << where;
      EXPECT_NEAR(a.events[i].t, b.events[i].t, 1e-9) << where;
    }
    ASSERT_EQ(a.t.size(), b.t.size()) << where;
    for (const auto& s : logged) {
      const auto ya = a.column(s), yb = b.column(s);
      for (std::size_t i = 0; i < ya.size(); ++i)
        ASSERT_NEAR(ya[i], yb[i], 1e-6 * (1.0 + std::fabs(yb[i])))
            << where << ": " << s << " at t = " << a.t[i];
    }
    ++compared;
    if (a.stats.zero_crossings > 0) ++with_events;
  }
  EXPECT_GE(compared, 25);
  EXPECT_GE(with_events, 15);
}

TEST(LinearFold, ANonFiniteValueReadOnlyByTheRootFunctionNamesTheBlockThatMadeIt) {
  // t -> gain 1e308 -> gain 2 -> relay -> integrator: the gains' outputs feed nothing the
  // derivatives read (the relay's output is its state), only its zero-crossing functions; the
  // second one's is infinite past t = 0.8988 (DBL_MAX / 2e308). The folded root function
  // computes it from t alone; the message still names that gain.
  Diagram d;
  d.add("Clock", "t");
  d.add("Gain", "k1", {{"k", 1e308}});
  d.add("Gain", "k2", {{"k", 2.0}});
  d.add("Relay", "relay", {{"on_point", 1e308}, {"off_point", -1.0}});
  d.add("Integrator", "x");
  d.connect("t.y", "k1.u");
  d.connect("k1.y", "k2.u");
  d.connect("k2.y", "relay.u");
  d.connect("relay.y", "x.u");
  SimOptions o;
  o.t_end = 1.0;
  o.output_step = 0.25;
  o.log = {"x.y"};
  EXPECT_THROW_MSG(simulate(d, o), SolverError, "block \"k2\" (type Gain): output \"y\" is NaN",
                   "infinite at t = 0.89");
}

}  // namespace
}  // namespace blocksim

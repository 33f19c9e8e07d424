// Sizes refused before the work they would cost (blocksim/limits.hpp): a port wider than
// kMaxPortWidth, a block declaring more than kMaxBlockElements, a model or a load beyond
// kMaxModelElements, a dense or band Newton matrix beyond kMaxLinearEntries. Each gives a located
// blocksim::Error, never std::bad_alloc, and none of these tests allocates more than a few MB.
#include <gtest/gtest.h>

#include <cmath>
#include <new>
#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/limits.hpp"
#include "blocksim/model.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

namespace blocksim {
namespace {

// A source of `width` zeros that allocates nothing by its width: only the declared ports cost.
class WideSource : public Block {
 public:
  explicit WideSource(int width) {
    add_output("y", width, Feedthrough::none());
    declare_no_time_events();
  }
  void calc_output(const Context&, int, double* y) const override { y[0] = 0; }
};

// `inputs` inputs and one output of `width`, declared elementwise (as Sum does).
class WideSum : public Block {
 public:
  WideSum(int inputs, int width) {
    for (int i = 0; i < inputs; ++i) add_input("u" + std::to_string(i), width);
    add_output("y", width);
    for (int i = 0; i < inputs; ++i) declare_diagonal(Of::output(0), Wrt::input(i), width);
  }
  void calc_output(const Context&, int, double*) const override {}
};

Json gain_file(double width) {
  Json doc = Json::parse(R"({"version": 1, "blocks": [{"name": "c", "type": "Clock"},
      {"name": "g", "type": "Gain", "params": {"k": 2}},
      {"name": "m", "type": "Memory"}],
    "connections": [["c.y", "g.u"], ["g.y", "m.u"]]})");
  doc["blocks"][1]["params"]["width"] = width;
  doc["blocks"][2]["params"]["width"] = width;
  return doc;
}

TEST(SizeLimits, AWidthParameterBeyondThePortLimitIsALocatedParamError) {
  // Before: the Gain and the Memory of width 4e8 ended in std::bad_alloc (after trying to
  // allocate gigabytes); now each is refused by its parameter check, before it allocates.
  try {
    load_diagram_json(gain_file(4e8), "wide.json");
    FAIL() << "expected a DiagramError";
  } catch (const DiagramError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("wide.json:/blocks/1/params/width"), std::string::npos) << m;
    EXPECT_NE(m.find("wide.json:/blocks/2/params/width"), std::string::npos) << m;
    EXPECT_NE(m.find("must be in [1, 1e6], got 4e8"), std::string::npos) << m;
  }
  // At the limit both blocks are built: the load goes on to the (mismatched) Clock connection.
  EXPECT_THROW_MSG(load_diagram_json(gain_file(kMaxPortWidth), "wide.json"), DiagramError,
                   "wide.json:/connections/0: width mismatch connecting c.y (width 1) to g.u "
                   "(width 1000000)");
}

TEST(SizeLimits, PortsWiderThanTheLimitAreRefusedByTheBlockBase) {
  EXPECT_THROW_MSG(WideSource(kMaxPortWidth + 1), ParamError, "parameter \"width\"",
                   "must be in [1, 1e6], got 1000001 (output \"y\")");
  EXPECT_THROW_MSG(WideSource(0), ParamError, "got 0 (output \"y\")");
  EXPECT_NO_THROW(WideSource{kMaxPortWidth});
}

TEST(SizeLimits, ABlockDeclaringTooManyElementsStopsBeforeAllocatingThem) {
  // 64 inputs of 1e6 would declare 64e6 ports elements and 64e6 partials (about 1.5 GB).
  EXPECT_THROW_MSG(WideSum(64, kMaxPortWidth), DiagramError,
                   "more than 10000000 elements (port widths, states, zero crossings and "
                   "Jacobian entries together) at input \"u10\"");
  // 5 inputs of 1e6: 6e6 port elements, then the partials pass the limit.
  EXPECT_THROW_MSG(WideSum(5, kMaxPortWidth), DiagramError, "at Jacobian entry");
  EXPECT_NO_THROW((WideSum{2, 1000}));
  // The built-in Sum says which block and parameter set it up.
  Diagram d;
  EXPECT_THROW_MSG(d.add("Sum", "s", {{"signs", std::string(20, '+')}, {"width", kMaxPortWidth}}),
                   DiagramError, "block \"s\" (type Sum)", "more than 10000000 elements");
}

TEST(SizeLimits, AModelBeyondTheElementLimitIsRefusedAtCompileNamingTheLargestBlock) {
  Diagram d;
  const long blocks = kMaxModelElements / kMaxPortWidth;  // exactly at the limit: compiles
  for (long i = 0; i < blocks; ++i)
    d.add_block("w" + std::to_string(i), std::make_shared<WideSource>(kMaxPortWidth));
  d.add_block("small", std::make_shared<WideSource>(10));
  EXPECT_THROW_MSG(Model{d}, DiagramError, "the model has 20000010 signal, state and",
                   "more than 20000000", "the largest block, \"w0\", has 1000000");
}

TEST(SizeLimits, TheLoaderCountsElementsAfterEachBlockAndStopsBuilding) {
  Json doc = {{"version", 1}, {"blocks", Json::array()}};
  for (int i = 0; i < 100; ++i)
    doc["blocks"].push_back(
        {{"name", "c" + std::to_string(i)}, {"type", "Constant"}, {"params", {{"value", 1}}}});
  doc["blocks"][7]["params"]["value"] = Json::array({1, 2, 3, 4, 5});
  LoadOptions o;
  o.limits.max_elements = 10;  // blocks 0..6 (7), then block 7 (5 more) passes it
  try {
    load_diagram_json(doc, "many.json", ".", o);
    FAIL() << "expected a DiagramError";
  } catch (const DiagramError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("many.json:/blocks/7: block \"c7\" (type Constant): more than 10 port, "
                     "state and Jacobian elements in this load (at c7, 5 of them"),
              std::string::npos)
        << m;
    EXPECT_EQ(m.find("problems"), std::string::npos) << "reported once: " << m;
  }
  o.limits.max_elements = 104;
  EXPECT_NO_THROW(load_diagram_json(doc, "many.json", ".", o));
}

TEST(SizeLimits, AConstructorThatThrowsSomethingElseIsALocatedProblemOfTheLoad) {
  // A plugin's constructor running out of memory (or throwing its own exception type) is
  // reported at the block's pointer, like a ParamError, not as an unlocated std::exception.
  Registry registry;
  BlockType t;
  t.name = "Greedy";
  t.defaults = Json::object();
  t.create = [](const Json&) -> std::shared_ptr<Block> { throw std::bad_alloc(); };
  t.normalize = [](const Json& p) { return p; };
  registry.add(t);
  const Json doc = Json::parse(R"({"version": 1, "blocks": [{"name": "g", "type": "Greedy"}]})");
  EXPECT_THROW_MSG(load_diagram_json(doc, "greedy.json", ".", LoadOptions{}, registry),
                   DiagramError, "greedy.json:/blocks/0: block \"g\"",
                   "building the block failed: std::bad_alloc");
}

// dx/dt = -x for `n` states: an Integrator of width n fed back through a Gain.
Diagram decay_chain(int n) {
  Diagram d;
  d.add("Integrator", "x", {{"x0", std::vector<double>(n, 1.0)}});
  d.add("Gain", "g", {{"k", -1.0}, {"width", n}});
  d.connect("x.y", "g.u");
  d.connect("g.y", "x.u");
  return d;
}

TEST(SizeLimits, ADenseNewtonMatrixBeyondTheLimitIsRefusedBeforeTheSolverStarts) {
  const Model model(decay_chain(5000));  // 25e6 entries dense
  SimOptions o;
  o.t_end = 0.1;
  o.linear_solver = LinearSolver::Dense;
  o.log = {"x.y"};
  try {
    simulate(model, o);
    FAIL() << "expected a ParamError";
  } catch (const ParamError& e) {  // a setting that cannot work: bad input, before any step
    const std::string m = e.what();
    EXPECT_EQ(e.param(), "linear_solver");
    EXPECT_NE(m.find("the dense Newton matrix of 5000 states would hold 2.5e7 entries, more "
                     "than 1.6e7"),
              std::string::npos)
        << m;
    EXPECT_NE(e.hint().find("linear_solver to \"sparse\""), std::string::npos) << e.hint();
  }
  o.linear_solver = LinearSolver::Auto;  // diagonal: auto takes the band (one diagonal)
  const Result r = simulate(model, o);
  EXPECT_EQ(r.linear_solver, "band (upper 0, lower 0)");
  EXPECT_NEAR(r.series.at(0).data.back(), std::exp(-0.1), 1e-5);
}

// y = f(u) of `width` that declares no partials: taken to be dense, width^2 entries.
class WideOpaque : public Block {
 public:
  explicit WideOpaque(int width = 5000) {
    add_input("u", width);
    add_output("y", width);
  }
  void calc_output(const Context&, int, double* y) const override { y[0] = 0; }
};

// Two states, inputs of widths 3 and 2, an output of 4 through input 0 and one of 1 through
// none, no declared partials.
class SmallOpaque : public Block {
 public:
  SmallOpaque() {
    add_input("a", 3);
    add_input("b", 2);
    add_output("y", 4, Feedthrough::inputs({0}));
    add_output("z", 1, Feedthrough::none());
    add_states({0.0, 0.0});
  }
  void calc_output(const Context&, int, double* y) const override { y[0] = 0; }
  void calc_derivatives(const Context&, double* dx) const override { dx[0] = dx[1] = 0; }
};

TEST(SizeLimits, ADenseDefaultPatternBeyondTheLimitIsRefusedAtCompileNamingTheBlock) {
  // Before: its Jacobian pattern (2.5e7 entries, 400 MB) was built by every run; a wider block
  // exhausted memory. The count comes first now, without building it.
  const WideOpaque probe;
  EXPECT_EQ(probe.jacobian_pattern_size(), 25'000'000);
  Diagram d;
  d.add_block("src", std::make_shared<WideSource>(5000), "WideSource");
  d.add_block("f", std::make_shared<WideOpaque>(), "WideOpaque");
  d.connect("src.y", "f.u");
  try {
    const Model m(d);
    FAIL() << "expected a DiagramError";
  } catch (const DiagramError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("block \"f\" (type WideOpaque): its Jacobian pattern would have 25000000 "
                     "entries, more than 10000000 (it declares no partial derivatives"),
              std::string::npos)
        << m;
    EXPECT_NE(e.hint().find("declare_partial"), std::string::npos) << e.hint();
  }
  // Under the limit one by one, over the model's together: 2.5e6 entries each (1600 wide).
  Diagram many;
  for (int k = 0; k < 9; ++k) {
    const std::string s = "s" + std::to_string(k), f = "f" + std::to_string(k);
    many.add_block(s, std::make_shared<WideSource>(1600), "WideSource");
    many.add_block(f, std::make_shared<WideOpaque>(1600), "WideOpaque");
    many.connect(s + ".y", f + ".u");
  }
  try {
    const Model m(many);
    FAIL() << "expected a DiagramError";
  } catch (const DiagramError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the blocks' Jacobian patterns would have 23040000 entries together, more "
                     "than 20000000 (the largest, block \"f0\" (type WideOpaque), has 2560000)"),
              std::string::npos)
        << m;
  }
  // The count agrees with the pattern built, declared or dense by default.
  const SmallOpaque opaque;
  EXPECT_EQ(opaque.jacobian_pattern_size(), 2 * (2 + 5) + 4 * (2 + 3) + 1 * 2);
  EXPECT_EQ(opaque.jacobian_pattern_size(),
            static_cast<long long>(opaque.jacobian_pattern().size()));
  const WideSum sum(3, 4);
  EXPECT_EQ(sum.jacobian_pattern_size(), static_cast<long long>(sum.jacobian_pattern().size()));
}

}  // namespace
}  // namespace blocksim

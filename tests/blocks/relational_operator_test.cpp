// RelationalOperator: the switching instants of sin t against a level, every operator at a tie
// and apart, a jump onto equality (the refresh), a snapshot continuation and parameter errors.
#include "blocksim/blocks/relational_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// (sin t <op> 0.5) and its integral.
Diagram sine_against_half(const char* op) {
  Diagram d;
  d.add("Sine", "s");
  d.add("Constant", "half", {{"value", {0.5}}});
  d.add("RelationalOperator", "rel", {{"operator", op}});
  d.add("Integrator", "i");
  d.connect("s.y", "rel.u1");
  d.connect("half.y", "rel.u2");
  d.connect("rel.y", "i.u");
  return d;
}

}  // namespace

TEST(RelationalOperator, SwitchesAtTheCrossingsOfASine) {
  const Result r = simulate(sine_against_half(">"), tight_options(2 * kPi, 0.01));
  const auto ev = events_of(r, "rel");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_NEAR(ev[0].t, kPi / 6, 1e-8);
  EXPECT_EQ(ev[0].what, "zero crossing \"above\" (rising)");
  EXPECT_NEAR(ev[1].t, 5 * kPi / 6, 1e-8);
  EXPECT_EQ(ev[1].what, "zero crossing \"below\" (falling)");
  const auto y = r.column("rel.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double s = std::sin(r.t[i]);
    if (std::fabs(s - 0.5) > 1e-7) {
      EXPECT_EQ(y[i], s > 0.5 ? 1.0 : 0.0) << "t = " << r.t[i];
    }
  }
  EXPECT_NEAR(r.column("i.y").back(), 2 * kPi / 3, 1e-8);  // true on (pi/6, 5 pi/6)
  // "<=" is the complement: true for 2 pi - 2 pi / 3.
  EXPECT_NEAR(simulate(sine_against_half("<="), tight_options(2 * kPi, 0.1)).column("i.y").back(),
              4 * kPi / 3, 1e-8);
}

TEST(RelationalOperator, EveryOperatorAtATieAndApart) {
  const std::vector<std::pair<const char*, std::vector<double>>> cases = {
      // u1 = u2 = 1, then u1 = 1 < u2 = 2, then u1 = 2 > u2 = 1
      {"==", {1, 0, 0}}, {"~=", {0, 1, 1}}, {"<", {0, 1, 0}},
      {"<=", {1, 1, 0}}, {">", {0, 0, 1}},  {">=", {1, 0, 1}}};
  for (const auto& [op, expected] : cases) {
    Diagram d;
    d.add("Constant", "a", {{"value", {1.0, 1.0, 2.0}}});
    d.add("Constant", "b", {{"value", {1.0, 2.0, 1.0}}});
    d.add("RelationalOperator", "rel", {{"operator", op}, {"width", 3}});
    d.connect("a.y", "rel.u1");
    d.connect("b.y", "rel.u2");
    const Result r = simulate(d, tight_options(1.0, 1.0));
    EXPECT_EQ(r.get("rel.y").data, (std::vector<double>{expected[0], expected[1], expected[2],
                                                        expected[0], expected[1], expected[2]}))
        << op;
    EXPECT_TRUE(r.events.empty()) << op;
  }
}

TEST(RelationalOperator, JumpOntoEqualityIsSeenAtTheJump) {
  Diagram d;
  d.add("Step", "s", {{"time", 1.0}, {"final", 0.5}});
  d.add("Constant", "half", {{"value", {0.5}}});
  d.add("RelationalOperator", "rel");
  d.add("Integrator", "i");
  d.connect("s.y", "rel.u1");
  d.connect("half.y", "rel.u2");
  d.connect("rel.y", "i.u");
  const Result r = simulate(d, tight_options(2.0, 0.5));
  EXPECT_EQ(r.column("rel.y"), (std::vector<double>{0, 0, 1, 1, 1}));
  EXPECT_NEAR(r.column("i.y").back(), 1.0, 1e-10);
}

TEST(RelationalOperator, SnapshotContinuationMatchesTheWholeRun) {
  EXPECT_LT(continuation_error(sine_against_half(">="), 1.5, 7.0, 0.1, "i.y"), 1e-7);
}

TEST(RelationalOperator, ParameterErrors) {
  const auto& t = RelationalOperator::param_table();
  EXPECT_THROW_MSG(RelationalOperator(t.parse({{"operator", "!="}})), ParamError, "operator", "~=");
  EXPECT_THROW_MSG(RelationalOperator(t.parse({{"width", 0}})), ParamError, "width");
}

// LogicalOperator: the truth tables (any nonzero is true), XOR over three inputs, NOT, logic
// signals from RelationalOperators switching at located crossings, and parameter errors.
#include "blocksim/blocks/logical_operator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// The first logged row of op over the constant inputs (width 4).
std::vector<double> table(const char* op, const std::vector<std::vector<double>>& inputs) {
  Diagram d;
  d.add("LogicalOperator", "l",
        {{"operator", op}, {"inputs", static_cast<int>(inputs.size())}, {"width", 4}});
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string c = "c" + std::to_string(i + 1);
    d.add("Constant", c, {{"value", inputs[i]}});
    d.connect(c + ".y", "l.u" + std::to_string(i + 1));
  }
  const Result r = simulate(d, tight_options(1.0, 1.0));
  const Series& y = r.get("l.y");
  return std::vector<double>(y.data.begin(), y.data.begin() + 4);
}

}  // namespace

TEST(LogicalOperator, TruthTables) {
  const std::vector<std::vector<double>> ab = {{0, 0, 1, 1}, {0, 2, 0, -3}};
  EXPECT_EQ(table("AND", ab), (std::vector<double>{0, 0, 0, 1}));
  EXPECT_EQ(table("OR", ab), (std::vector<double>{0, 1, 1, 1}));
  EXPECT_EQ(table("NAND", ab), (std::vector<double>{1, 1, 1, 0}));
  EXPECT_EQ(table("NOR", ab), (std::vector<double>{1, 0, 0, 0}));
  EXPECT_EQ(table("XOR", ab), (std::vector<double>{0, 1, 1, 0}));
  // XOR of three: true for an odd number of true inputs.
  EXPECT_EQ(table("XOR", {{1, 1, 1, 0}, {1, 1, 0, 0}, {1, 0, 0, 0}}),
            (std::vector<double>{1, 0, 1, 0}));
  EXPECT_EQ(table("NOT", {{0, 0.5, -1, 0}}), (std::vector<double>{1, 0, 0, 1}));
  EXPECT_EQ(table("AND", {{1e-300, 0, 1, 1}}), (std::vector<double>{1, 0, 1, 1}));  // one input
}

TEST(LogicalOperator, LogicSignalsSwitchAtTheirCrossings) {
  // (sin t > 0) AND (cos t > 0): true on (0, pi/2) + 2 k pi; the switches at pi/2 and 2 pi are
  // the RelationalOperators' located crossings, so the integral over [0, 3 pi] is exact.
  Diagram d;
  d.add("Sine", "s");
  d.add("Sine", "c", {{"phase", kPi / 2}});
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("RelationalOperator", "sp", {{"operator", ">"}});
  d.add("RelationalOperator", "cp", {{"operator", ">"}});
  d.add("LogicalOperator", "and");
  d.add("Integrator", "i");
  d.connect("s.y", "sp.u1");
  d.connect("zero.y", "sp.u2");
  d.connect("c.y", "cp.u1");
  d.connect("zero.y", "cp.u2");
  d.connect("sp.y", "and.u1");
  d.connect("cp.y", "and.u2");
  d.connect("and.y", "i.u");
  const Result r = simulate(d, tight_options(3 * kPi, 0.01));
  EXPECT_NEAR(r.column("i.y").back(), kPi, 1e-8);  // (0, pi/2) and (2 pi, 5 pi / 2)
  const auto y = r.column("and.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double s = std::sin(r.t[i]), c = std::cos(r.t[i]);
    if (std::fabs(s) > 1e-7 && std::fabs(c) > 1e-7) {
      EXPECT_EQ(y[i], s > 0 && c > 0 ? 1.0 : 0.0) << "t = " << r.t[i];
    }
  }
}

TEST(LogicalOperator, ParameterErrors) {
  const auto& t = LogicalOperator::param_table();
  EXPECT_THROW_MSG(LogicalOperator(t.parse({{"operator", "NOT"}})), ParamError, "inputs",
                   "must be 1 for NOT, got 2");
  EXPECT_THROW_MSG(LogicalOperator(t.parse({{"operator", "and"}})), ParamError, "operator", "AND");
  EXPECT_THROW_MSG(LogicalOperator(t.parse({{"inputs", 0}})), ParamError, "inputs");
  EXPECT_THROW_MSG(LogicalOperator(t.parse({{"inputs", 65}})), ParamError, "inputs");
}

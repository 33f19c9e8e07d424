// The Fcn block's expression compiler (blocks/src/fcn_program.hpp) against muParser, which
// evaluated Fcn expressions before: 3000 random expressions over the shared syntax at random
// points, evaluated exactly and with freshly set modes; the modes held past a switch; the
// switching variables' zero crossings; syntax errors with their positions.
#include "fcn_program.hpp"

#include <gtest/gtest.h>
#include <muParser.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using blocksim::fcn::Program;
using blocksim::fcn::SyntaxError;
using blocksim::fcn::Variable;

namespace {

const std::vector<Variable> kVars = {{"t", 0}, {"u1", 1}, {"u2", 2}};

// A random expression of the syntax both parsers share, at most `depth` levels deep.
std::string random_expression(std::mt19937& rng, int depth) {
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  if (depth == 0 || pick(4) == 0) {
    switch (pick(5)) {
      case 0:
        return "t";
      case 1:
        return "u1";
      case 2:
        return "u2";
      case 3:
        return "pi";
      default:
        return std::to_string(pick(9)) + "." + std::to_string(pick(100));
    }
  }
  const auto sub = [&] { return random_expression(rng, depth - 1); };
  static const char* binary[] = {"+", "-", "*", "/", "^", "<", "<=", ">", ">=", "==", "!="};
  static const char* unary[] = {"sin", "cos",  "atan", "exp",  "sqrt",
                                "abs", "sign", "rint", "tanh", "log"};
  // muParser's && and || truncate their operands to integers (0.5 && 1 is 0), ours are C's
  // (and its ?:'s): their operands here are comparisons.
  const auto comparison = [&] {
    return "(" + sub() + " " + binary[5 + pick(6)] + " " + sub() + ")";
  };
  switch (pick(8)) {
    case 0:
    case 1:
      return sub() + " " + binary[pick(11)] + " " + sub();
    case 2:
      return "(" + sub() + binary[pick(11)] + sub() + ")";
    case 7:
      return comparison() + (pick(2) ? " && " : " || ") + comparison();
    case 3:
      return "-(" + sub() + ")";  // muParser refuses "--x"
    case 4:
      return std::string(unary[pick(10)]) + "(" + sub() + ")";
    case 5:
      return (pick(2) ? "min(" : "max(") + sub() + ", " + sub() + ", " + sub() + ")";
    default:
      return "(" + sub() + " ? " + sub() + " : " + sub() + ")";
  }
}

bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (std::isinf(a) || std::isinf(b)) return a == b;
  return std::fabs(a - b) <= 1e-11 * std::max(1.0, std::fabs(a));
}

}  // namespace

TEST(FcnProgram, AgreesWithMuParserOnRandomExpressions) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  double vars[3];
  mu::Parser p;
  p.DefineVar("t", &vars[0]);
  p.DefineVar("u1", &vars[1]);
  p.DefineVar("u2", &vars[2]);
  p.DefineConst("pi", M_PI);
  // The one difference on purpose: sign(NaN) is NaN (muParser's is 0, a NaN hidden).
  p.DefineFun(
      "sign", +[](double x) { return std::isnan(x) ? x : (x > 0) - (x < 0) + 0.0; });
  int compared = 0, switching = 0;
  for (int n = 0; n < 3000; ++n) {
    const std::string expr = random_expression(rng, 5);
    p.SetExpr(expr);
    std::unique_ptr<Program> compiled;
    try {
      compiled = std::make_unique<Program>(expr, kVars);
    } catch (const SyntaxError& e) {
      FAIL() << expr << ": " << e.what << " at " << e.position;
    }
    const Program& program = *compiled;
    if (program.switches() > 0) ++switching;
    std::vector<double> stack(program.stack_size()), modes(program.switches(), 7.0);
    for (int k = 0; k < 5; ++k) {
      for (double& v : vars) v = value(rng);
      double reference = 0;
      try {
        reference = p.Eval();
      } catch (const mu::Parser::exception_type& e) {
        FAIL() << expr << ": muParser: " << e.GetMsg();
      }
      ASSERT_TRUE(same(program.exact(vars, stack.data()), reference))
          << expr << " at " << vars[0] << ", " << vars[1] << ", " << vars[2] << ": "
          << program.exact(vars, stack.data()) << " against muParser's " << reference;
      program.update(vars, modes.data(), stack.data());
      ASSERT_FALSE(program.stale(vars, modes.data(), stack.data())) << expr;
      ASSERT_TRUE(same(program.value(vars, modes.data(), stack.data()), reference)) << expr;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 15000);
  EXPECT_GT(switching, 1500);  // most expressions have a switch
}

TEST(FcnProgram, PrecedenceAndAssociativityAsMuParsers) {
  const double vars[3] = {0.0, 0.5, 2.0};
  std::vector<double> stack(64);
  const std::pair<const char*, double> cases[] = {{"2^3^2", 512},
                                                  {"-2^2", -4},
                                                  {"2^-1", 0.5},
                                                  {"3>2>1", 0},
                                                  {"1?2:3?4:5", 2},
                                                  {"0?2:0?4:5", 5},
                                                  {"1+2==3", 1},
                                                  {"1?2:3+10", 2},
                                                  {"-u1<0", 1},
                                                  {"rint(2.5)", 3},
                                                  {"rint(-0.5)", 0},
                                                  {"min(3,1,2)", 1},
                                                  {"avg(1,2)", 1.5},
                                                  {"1>0+1", 0},
                                                  {"(1>0)+1", 2},
                                                  {"2*-3", -6},
                                                  {"floor(-0.5)", -1},
                                                  {"ceil(-0.5)", -0},
                                                  {"round(-2.5)", -3},
                                                  {"fix(-2.7)", -2},
                                                  {"mod(-1, 3)", 2},
                                                  {"rem(-1, 3)", -1},
                                                  {"mod(5, 0)", 5},
                                                  {"!u1", 0},
                                                  {"!(u1 > 1)", 1},
                                                  {"u2 && u1", 1},
                                                  {"0 || 0", 0},
                                                  {"1e3 + .5 + 5.", 1005.5},
                                                  {"_pi - pi", 0},
                                                  {"ln(e)", 1},
                                                  {"atan2(1, 1)", M_PI / 4}};
  for (const auto& [expr, expected] : cases) {
    const Program program(expr, kVars);
    EXPECT_EQ(program.exact(vars, stack.data()), expected) << expr;
  }
}

TEST(FcnProgram, HeldModesKeepTheBranchPastTheSwitch) {
  // floor(u1) + (u1 > 1 ? 10 : 0) + abs(u2) + min(u1, u2): modes set at u1 = 0.5, u2 = -1.
  const Program program("floor(u1) + (u1 > 1 ? 10 : 0) + abs(u2) + min(u1, u2)", kVars);
  ASSERT_EQ(program.switches(), 4);
  std::vector<double> stack(program.stack_size()), modes(4);
  double vars[3] = {0.0, 0.5, -1.0};
  program.update(vars, modes.data(), stack.data());
  EXPECT_EQ(program.value(vars, modes.data(), stack.data()), 0.0 + 0.0 + 1.0 - 1.0);
  // A trial point past every switch still reads the held branches: floor = 0, the comparison
  // false, abs(u2) = -u2, min = u2: smooth in u1 and u2.
  vars[1] = 1.7, vars[2] = 2.0;
  EXPECT_DOUBLE_EQ(program.value(vars, modes.data(), stack.data()), 0.0 + 0.0 - 2.0 + 2.0);
  EXPECT_TRUE(program.stale(vars, modes.data(), stack.data()));
  EXPECT_DOUBLE_EQ(program.exact(vars, stack.data()), 1.0 + 10.0 + 2.0 + 1.7);
  // The zero crossings: every switch's (up, down) pair has changed sign on one side.
  std::vector<double> g(8);
  vars[1] = 0.5, vars[2] = -1.0;
  program.zero_crossings(vars, modes.data(), stack.data(), g.data());
  const std::vector<double> before = g;
  vars[1] = 1.7, vars[2] = 2.0;
  program.zero_crossings(vars, modes.data(), stack.data(), g.data());
  for (int s = 0; s < 4; ++s)
    EXPECT_TRUE(before[2 * s] * g[2 * s] < 0 || before[2 * s + 1] * g[2 * s + 1] < 0)
        << program.switch_info()[s].name << ": " << before[2 * s] << " " << g[2 * s] << " "
        << before[2 * s + 1] << " " << g[2 * s + 1];
  // Once set again, the modes agree and give the exact value.
  program.update(vars, modes.data(), stack.data());
  EXPECT_FALSE(program.stale(vars, modes.data(), stack.data()));
  EXPECT_DOUBLE_EQ(program.value(vars, modes.data(), stack.data()), 1.0 + 10.0 + 2.0 + 1.7);
}

TEST(FcnProgram, TheBranchNotTakenIsNotEvaluated) {
  // sqrt of a negative and its switch in the branch not taken: no NaN, constant crossings.
  const Program program("u1 > 0 ? sqrt(u1) + abs(u2) : 0", kVars);
  std::vector<double> stack(program.stack_size()), modes(program.switches()), g(4);
  double vars[3] = {0.0, -1.0, -2.0};
  program.update(vars, modes.data(), stack.data());
  EXPECT_EQ(program.value(vars, modes.data(), stack.data()), 0.0);
  program.zero_crossings(vars, modes.data(), stack.data(), g.data());
  vars[2] = 3.0;  // abs's operand changes sign: not watched while its branch is not taken
  std::vector<double> after(4);
  program.zero_crossings(vars, modes.data(), stack.data(), after.data());
  EXPECT_EQ(g[2], after[2]);
  EXPECT_EQ(g[3], after[3]);
  EXPECT_FALSE(program.stale(vars, modes.data(), stack.data()));
}

TEST(FcnProgram, SyntaxErrorsNameTheirPosition) {
  const std::pair<const char*, std::string> cases[] = {
      {"sin(u1", "missing ')'"},         {"u1 + x", "unknown name \"x\""},
      {"u1 +", "end of the expression"}, {"2 u1", "name \"u1\" after a value"},
      {"u1 ? 1", "'?' without its ':'"}, {"u1 : 1", "':' without a '?'"},
      {"sin()", "unexpected ')'"},       {"mod(1)", "mod() takes 2 arguments, got 1"},
      {"sin", "needs its arguments"},    {"u1, 2, 3", "gives 3 values, not one"},
      {"(1, 2)", "unexpected ','"},      {"u1 # 2", "unexpected character '#'"},
      {"1e999", "bad number"},           {")", "unexpected ')'"},
      {"", "end of the expression"}};
  for (const auto& [expr, what] : cases) {
    try {
      const Program program(expr, kVars);
      ADD_FAILURE() << expr << " compiled";
    } catch (const SyntaxError& e) {
      EXPECT_NE(e.what.find(what), std::string::npos) << expr << ": " << e.what;
      EXPECT_GE(e.position, 0);
      EXPECT_LE(e.position, static_cast<int>(std::string(expr).size()));
    }
  }
  try {
    const Program program("u1 + x", kVars);
  } catch (const SyntaxError& e) {
    EXPECT_EQ(e.position, 5);
  }
}

TEST(FcnProgram, DeepNestingCostsNoRecursion) {
  // 4000 nested parentheses and 2000 nested ternaries compile and evaluate.
  const std::string parens = std::string(4000, '(') + "u1" + std::string(4000, ')');
  std::string ternary;
  for (int k = 0; k < 2000; ++k)
    ternary += "u1 > " + std::to_string(k) + " ? " + std::to_string(k) + " : ";
  ternary += "-1";
  const double vars[3] = {0.0, 1500.5, 0.0};
  const Program a(parens, kVars), b(ternary, kVars);
  std::vector<double> sa(a.stack_size()), sb(b.stack_size());
  EXPECT_EQ(a.exact(vars, sa.data()), 1500.5);
  EXPECT_EQ(b.exact(vars, sb.data()), 0.0);  // the first condition holds
  EXPECT_EQ(b.switches(), 2000);
}

// Product: products and quotients against direct arithmetic, element-wise over a width, the
// reciprocal of a single '/', division by zero caught by the engine naming the block, errors.
#include "blocksim/blocks/product.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Product, MultipliesAndDividesPerInput) {
  Diagram d;
  d.add("Sine", "a", {{"bias", 2.0}});
  d.add("Ramp", "b", {{"initial_output", 1.0}});
  d.add("Constant", "c", {{"value", {4.0}}});
  d.add("Product", "p", {{"ops", "*|*/"}});
  d.connect("a.y", "p.u1");
  d.connect("b.y", "p.u2");
  d.connect("c.y", "p.u3");
  SimOptions opt;
  opt.t_end = 2.0;
  opt.output_step = 0.1;
  const Result r = simulate(d, opt);
  const auto y = r.column("p.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(y[i], (2.0 + std::sin(t)) * (1.0 + t) / 4.0, 1e-15) << "t = " << t;
  }
}

TEST(Product, ElementWiseOverAWidthAndReciprocal) {
  Diagram d;
  d.add("Constant", "a", {{"value", {2.0, -3.0, 0.5}}});
  d.add("Constant", "b", {{"value", {4.0, 6.0, -0.25}}});
  d.add("Product", "q", {{"ops", "/*"}, {"width", 3}});
  d.add("Product", "inv", {{"ops", "/"}, {"width", 3}});
  d.connect("a.y", "q.u1");
  d.connect("b.y", "q.u2");
  d.connect("b.y", "inv.u1");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 1.0;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.get("q.y").data, (std::vector<double>{2.0, -2.0, -0.5, 2.0, -2.0, -0.5}));
  EXPECT_EQ(r.get("inv.y").data,
            (std::vector<double>{0.25, 1.0 / 6.0, -4.0, 0.25, 1.0 / 6.0, -4.0}));
}

TEST(Product, DivisionByExactZeroStopsTheRunNamingTheBlock) {
  // The divisor steps from 1 to 0 at t = 0.5: y = 1 / 0 = inf there.
  Diagram d;
  d.add("Constant", "one");
  d.add("Step", "s", {{"time", 0.5}, {"initial", 1.0}, {"final", 0.0}});
  d.add("Product", "ratio", {{"ops", "*/"}});
  d.connect("one.y", "ratio.u1");
  d.connect("s.y", "ratio.u2");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.1;
  try {
    simulate(d, opt);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "block \"ratio\" (type Product): output \"y\" is NaN or infinite at t = 0.5"),
              std::string::npos)
        << e.what();
    EXPECT_NEAR(e.time(), 0.5, 1e-15);
    ASSERT_TRUE(e.partial_result());
    EXPECT_EQ(e.partial_result()->column("ratio.y").back(), 1.0);  // logged up to t = 0.4
  }
}

TEST(Product, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Product", "p", {{"ops", "*x"}}), ParamError, "block \"p\" (type Product)",
                   "parameter \"ops\": unexpected character 'x'",
                   "Hint: use only '*', '/' and '|'");
  EXPECT_THROW_MSG(d.add("Product", "p", {{"ops", "||"}}), ParamError,
                   "parameter \"ops\": needs at least one '*' or '/'");
  EXPECT_THROW_MSG(d.add("Product", "p", {{"ops", std::string(65, '*')}}), ParamError,
                   "parameter \"ops\": at most 64 inputs");
  EXPECT_THROW_MSG(d.add("Product", "p", {{"width", 0}}), ParamError,
                   "parameter \"width\": must be in [1, 1e6], got 0");
  Product::Params p;
  p.width = -2;
  EXPECT_THROW_MSG(Product{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got -2");
}

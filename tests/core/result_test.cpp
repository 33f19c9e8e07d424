#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Result, CsvHasHeaderAndFullPrecisionRows) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, 0.1}}});
  d.add("Integrator", "i", {{"x0", {0.0, 0.0}}});
  d.connect("c.y", "i.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.5;
  opt.log = {"i"};  // a block name logs all its outputs
  const Result r = simulate(d, opt);
  std::ostringstream os;
  r.write_csv(os);
  std::istringstream is(os.str());
  std::string header, row0, row1, row2;
  std::getline(is, header);
  std::getline(is, row0);
  std::getline(is, row1);
  std::getline(is, row2);
  EXPECT_EQ(header, "t,i.y[0],i.y[1]");
  EXPECT_EQ(row0, "0,0,0");
  double t = 0, y0 = 0, y1 = 0;
  ASSERT_EQ(std::sscanf(row2.c_str(), "%lf,%lf,%lf", &t, &y0, &y1), 3) << row2;
  EXPECT_EQ(t, 1.0);
  EXPECT_NEAR(y0, 1.0, 1e-12);
  EXPECT_NEAR(y1, 0.1, 1e-12);
  EXPECT_THROW_MSG(r.get("c.y"), DiagramError, "signal \"c.y\" was not logged");
  EXPECT_THROW_MSG(r.write_csv("/nonexistent-dir/x.csv"), Error,
                   "the folder \"/nonexistent-dir\" does not exist");
}

TEST(Result, StatisticsAreFilled) {
  Diagram d;
  d.add("Step", "s", {{"time", 0.5}});
  d.add("Integrator", "i");
  d.connect("s.y", "i.u");
  SimOptions opt;
  opt.t_end = 1.0;
  const Result r = simulate(d, opt);
  EXPECT_GT(r.stats.steps, 0);
  EXPECT_GE(r.stats.rhs_evals, r.stats.steps);
  EXPECT_EQ(r.stats.time_events, 1);
  EXPECT_EQ(r.stats.reinits, 1);
  EXPECT_TRUE(r.ok);
}

TEST(Result, StatisticsAddUp) {
  SolverStats a, b;
  a.steps = 1, a.rhs_evals = 2, a.jac_evals = 3, a.root_evals = 4, a.error_test_failures = 5;
  a.nonlinear_iterations = 6, a.nonlinear_failures = 7, a.zero_crossings = 8, a.time_events = 9;
  a.sample_hits = 10, a.reinits = 11;
  b = a;
  b += a;
  EXPECT_EQ(b.steps, 2);
  EXPECT_EQ(b.rhs_evals, 4);
  EXPECT_EQ(b.jac_evals, 6);
  EXPECT_EQ(b.root_evals, 8);
  EXPECT_EQ(b.error_test_failures, 10);
  EXPECT_EQ(b.nonlinear_iterations, 12);
  EXPECT_EQ(b.nonlinear_failures, 14);
  EXPECT_EQ(b.zero_crossings, 16);
  EXPECT_EQ(b.time_events, 18);
  EXPECT_EQ(b.sample_hits, 20);
  EXPECT_EQ(b.reinits, 22);
}

// Clock: y = t at the logged times, from a later start, its integral t^2 / 2, a comparison
// against a level located at the level, and parameter errors.
#include "blocksim/blocks/clock.hpp"

#include <gtest/gtest.h>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

TEST(Clock, OutputIsTheTime) {
  Diagram d;
  d.add("Clock", "c");
  d.add("Integrator", "i");
  d.add("Constant", "level", {{"value", {1.5}}});
  d.add("RelationalOperator", "after", {{"operator", ">="}});
  d.connect("c.y", "i.u");
  d.connect("c.y", "after.u1");
  d.connect("level.y", "after.u2");
  SimOptions o = tight_options(3.0, 0.25);
  o.t_start = 0.5;
  const Result r = simulate(d, o);
  const auto y = r.column("c.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) EXPECT_EQ(y[i], r.t[i]);
  EXPECT_NEAR(r.column("i.y").back(), (9.0 - 0.25) / 2, 1e-8);
  // Located at t = 1.5 exactly (y = t is exact), u1 = u2 is a mode of its own: then a second
  // crossing follows a moment later.
  const auto ev = events_of(r, "after");
  ASSERT_GE(ev.size(), 1u);
  ASSERT_LE(ev.size(), 2u);
  for (const auto& e : ev) EXPECT_NEAR(e.t, 1.5, 1e-8);
  EXPECT_EQ(r.column("after.y").back(), 1.0);
}

TEST(Clock, ParameterErrors) {
  EXPECT_THROW(Clock(Clock::param_table().parse({{"decimation", 1}})), ParamError);
}

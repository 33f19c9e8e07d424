// Backlash (sampled): a hand-computed sequence of a triangle input taking up the play both ways,
// the initial output and offset, vectors, a snapshot continuation and parameter errors.
#include "blocksim/blocks/backlash.hpp"

#include <gtest/gtest.h>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// u = t up to t = 1, then 2 - t (two Ramps); deadband 1, sampled every 0.25.
Diagram triangle(const Json& extra = Json::object()) {
  Diagram d;
  d.add("Ramp", "up");
  d.add("Ramp", "down", {{"slope", -2.0}, {"start_time", 1.0}});
  d.add("Backlash", "b", merged({{"deadband", 1.0}, {"sample_time", 0.25}}, extra));
  feed_sum(d, "up", "down", "b.u");
  return d;
}

}  // namespace

TEST(Backlash, HandComputedSequence) {
  // u at the hits: 0, .25, .5, .75, 1, .75, .5, .25, 0, -.25, -.5, -.75, -1. y stays at 0 until
  // u - 1/2 passes it, follows u - 1/2 up to 0.5, holds while u turns back through the play and
  // follows u + 1/2 down from u = 0 on.
  const Result r = simulate(triangle(), between_hits(13, 0.25));
  const std::vector<double> expected = {0,   0,   0,    0.25, 0.5,   0.5, 0.5,
                                        0.5, 0.5, 0.25, 0.0,  -0.25, -0.5};
  EXPECT_EQ(r.column("b.y"), expected);
}

TEST(Backlash, InitialAndOffset) {
  // initial = 2: held until the first hit at 0.5 (u = 0.5), there pushed down to u + 1/2 = 1;
  // u = 0.75 and 1 then stay within the play around 1: held.
  const Result r = simulate(triangle({{"initial", 2.0}, {"offset", 0.5}}), between_hits(5, 0.25));
  EXPECT_EQ(r.column("b.y"), (std::vector<double>{2, 2, 1, 1, 1}));
}

TEST(Backlash, VectorElementsHaveTheirOwnPlay) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, -3.0}}});
  d.add("Backlash", "b", {{"deadband", 2.0}, {"sample_time", 0.5}, {"width", 2}});
  d.connect("c.y", "b.u");
  SimOptions o = tight_options(1.0, 0);
  o.output_times = {0.25, 0.75};
  const Result r = simulate(d, o);  // 1 is inside the play around 0; -3 pushes y to -2
  EXPECT_EQ(r.get("b.y").data, (std::vector<double>{0.0, -2.0, 0.0, -2.0}));
}

TEST(Backlash, SnapshotContinuationMatchesTheWholeRun) {
  // t1 = 1.3 while the output is held in the play (the state is carried), between hits.
  EXPECT_LT(continuation_error(triangle(), 1.3, 3.0, 0.05, "b.y"), 1e-12);
}

TEST(Backlash, ParameterErrors) {
  const auto& t = Backlash::param_table();
  EXPECT_THROW_MSG(Backlash(t.parse({{"deadband", 1.0}})), ParamError, "sample_time");
  EXPECT_THROW_MSG(Backlash(t.parse({{"sample_time", 0.1}, {"deadband", -1.0}})), ParamError,
                   "deadband");
  EXPECT_THROW_MSG(Backlash(t.parse({{"sample_time", 0.1}, {"width", 0}})), ParamError, "width");
}

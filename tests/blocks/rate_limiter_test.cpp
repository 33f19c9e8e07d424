// RateLimiter (sampled): a hand-computed sequence with rising and falling limits, the output
// before the first hit, tracking when u moves slowly, vectors, a snapshot continuation and
// parameter errors.
#include "blocksim/blocks/rate_limiter.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// u = 0, 1 from t = 0.25, -0.5 from t = 0.85, limited to +2/s and -3/s, Ts = 0.1.
Diagram two_steps(const Json& extra = Json::object()) {
  Diagram d;
  d.add("Step", "up", {{"time", 0.25}});
  d.add("Step", "down", {{"time", 0.85}, {"final", -1.5}});
  d.add("RateLimiter", "rl",
        merged({{"rising_rate", 2.0}, {"falling_rate", -3.0}, {"sample_time", 0.1}}, extra));
  feed_sum(d, "up", "down", "rl.u");
  return d;
}

}  // namespace

TEST(RateLimiter, HandComputedSequence) {
  const Result r = simulate(two_steps(), between_hits(15, 0.1));
  // Steps of at most +0.2 and -0.3 per hit: up from the hit at 0.3, down from 0.9.
  const std::vector<double> expected = {0,   0,   0,   0.2, 0.4,  0.6,  0.8, 1.0,
                                        1.0, 0.7, 0.4, 0.1, -0.2, -0.5, -0.5};
  const auto y = r.column("rl.y");
  ASSERT_EQ(y.size(), expected.size());
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], expected[k], 1e-12) << k;
}

TEST(RateLimiter, InitialAndOffset) {
  // initial = 2: y = 2 until the first hit at 0.3, then steps of -0.3 toward u = 0 and 1.
  const Result r = simulate(two_steps({{"initial", 2.0}, {"offset", 0.3}}), between_hits(8, 0.1));
  const std::vector<double> expected = {2, 2, 2, 1.7, 1.4, 1.1, 1.0, 1.0};
  const auto y = r.column("rl.y");
  ASSERT_EQ(y.size(), expected.size());
  for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(y[k], expected[k], 1e-12) << k;
}

TEST(RateLimiter, SlowInputIsTrackedAtTheHits) {
  // |d/dt 0.5 sin t| <= 0.5 < 1: y[k] = u(t_k) exactly.
  Diagram d;
  d.add("Sine", "s", {{"amplitude", 0.5}});
  d.add("RateLimiter", "rl", {{"sample_time", 0.25}, {"width", 1}});
  d.connect("s.y", "rl.u");
  const auto y = simulate(d, between_hits(12, 0.25)).column("rl.y");
  ASSERT_EQ(y.size(), 12u);
  for (int k = 0; k < 12; ++k) EXPECT_NEAR(y[k], 0.5 * std::sin(0.25 * k), 1e-12) << k;
}

TEST(RateLimiter, VectorElementsAreLimitedSeparately) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, -1.0}}});
  d.add("RateLimiter", "rl", {{"sample_time", 0.5}, {"width", 2}});  // +-0.5 per hit
  d.connect("c.y", "rl.u");
  SimOptions o = tight_options(1.5, 0);
  o.output_times = {0.25, 0.75, 1.25};
  const Result r = simulate(d, o);
  EXPECT_EQ(r.get("rl.y").data, (std::vector<double>{0.5, -0.5, 1.0, -1.0, 1.0, -1.0}));
}

TEST(RateLimiter, SnapshotContinuationMatchesTheWholeRun) {
  // t1 = 0.55 while ramping up (the state is carried), between hits.
  EXPECT_LT(continuation_error(two_steps(), 0.55, 1.5, 0.05, "rl.y"), 1e-12);
}

TEST(RateLimiter, ParameterErrors) {
  const auto& t = RateLimiter::param_table();
  EXPECT_THROW_MSG(RateLimiter(t.parse({{"falling_rate", -1.0}})), ParamError, "sample_time");
  EXPECT_THROW_MSG(RateLimiter(t.parse({{"sample_time", 0.1}, {"rising_rate", 0.0}})), ParamError,
                   "rising_rate");
  EXPECT_THROW_MSG(RateLimiter(t.parse({{"sample_time", 0.1}, {"falling_rate", 1.0}})), ParamError,
                   "falling_rate", "must be < 0, got 1");
  EXPECT_THROW_MSG(RateLimiter(t.parse({{"sample_time", -0.1}})), ParamError, "sample_time");
}

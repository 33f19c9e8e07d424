// Quantizer: the steps of a quantized ramp and sine located at the rounding boundaries, the
// integral of the staircase, halves at the start, a jump, a snapshot continuation and parameter
// errors.
#include "blocksim/blocks/quantizer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/errors.hpp"
#include "switching_test_support.hpp"
#include "test_support.hpp"

using namespace blocksim;
using namespace switching_test;

namespace {

// quantize(sin t) with q = 0.5, and its integral.
Diagram quantized_sine() {
  Diagram d;
  d.add("Sine", "u");
  d.add("Quantizer", "q");
  d.add("Integrator", "i");
  d.connect("u.y", "q.u");
  d.connect("q.y", "i.u");
  return d;
}

}  // namespace

TEST(Quantizer, RampStepsAtTheHalfIntervals) {
  Diagram d;
  d.add("Ramp", "u");
  d.add("Quantizer", "q");
  d.add("Integrator", "i");
  d.connect("u.y", "q.u");
  d.connect("q.y", "i.u");
  const Result r = simulate(d, tight_options(2.0, 0.01));
  const auto ev = events_of(r, "q");
  ASSERT_EQ(ev.size(), 4u);  // 0.25, 0.75, 1.25, 1.75
  for (std::size_t k = 0; k < ev.size(); ++k) {
    EXPECT_NEAR(ev[k].t, 0.25 + 0.5 * static_cast<double>(k), 1e-8) << k;
    EXPECT_EQ(ev[k].what, "zero crossing \"up\" (rising)");
  }
  const auto y = r.column("q.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (std::fabs(std::fmod(r.t[i] + 0.25, 0.5)) > 1e-7) {
      EXPECT_EQ(y[i], 0.5 * std::round(r.t[i] / 0.5)) << r.t[i];
    }
  // 0.5 (0.5 + 1 + 1.5) + 2 * 0.25.
  EXPECT_NEAR(r.column("i.y").back(), 2.0, 1e-8);
}

TEST(Quantizer, SineStepsAtTheArcsinesOfTheBoundaries) {
  const Result r = simulate(quantized_sine(), tight_options(kPi, 0.01));
  // Up at asin 0.25 and asin 0.75, down at pi - asin 0.75 and pi - asin 0.25.
  const double a = std::asin(0.25), b = std::asin(0.75);
  const std::vector<std::pair<double, const char*>> expected = {
      {a, "zero crossing \"up\" (rising)"},
      {b, "zero crossing \"up\" (rising)"},
      {kPi - b, "zero crossing \"down\" (falling)"},
      {kPi - a, "zero crossing \"down\" (falling)"}};
  const auto ev = events_of(r, "q");
  ASSERT_EQ(ev.size(), expected.size());
  for (std::size_t k = 0; k < ev.size(); ++k) {
    EXPECT_NEAR(ev[k].t, expected[k].first, 1e-8) << k;
    EXPECT_EQ(ev[k].what, expected[k].second) << k;
  }
  // 0.5 on (a, pi - a) plus another 0.5 on (b, pi - b).
  EXPECT_NEAR(r.column("i.y").back(), 0.5 * (kPi - 2 * a) + 0.5 * (kPi - 2 * b), 1e-8);
}

TEST(Quantizer, HalvesRoundAwayFromZeroAtTheStartAndJumpsAreSeen) {
  Diagram d;
  d.add("Constant", "c", {{"value", {0.25, -0.25, 1.1}}});
  d.add("Step", "s", {{"time", 1.0}, {"final", 2.2}});
  d.add("Mux", "mx", {{"widths", {3.0, 1.0}}});
  d.add("Quantizer", "q", {{"width", 4}});
  d.connect("c.y", "mx.u1");
  d.connect("s.y", "mx.u2");
  d.connect("mx.y", "q.u");
  const Result r = simulate(d, tight_options(2.0, 1.0));
  EXPECT_EQ(r.get("q.y").data,
            (std::vector<double>{0.5, -0.5, 1.0, 0.0, 0.5, -0.5, 1.0, 2.0, 0.5, -0.5, 1.0, 2.0}));
}

TEST(Quantizer, SnapshotContinuationMatchesTheWholeRun) {
  EXPECT_LT(continuation_error(quantized_sine(), 1.0, 7.0, 0.1, "i.y"), 1e-7);
}

TEST(Quantizer, ParameterErrors) {
  const auto& t = Quantizer::param_table();
  EXPECT_THROW_MSG(Quantizer(t.parse({{"interval", 0.0}})), ParamError, "interval");
  EXPECT_THROW_MSG(Quantizer(t.parse({{"width", 0}})), ParamError, "width");
}

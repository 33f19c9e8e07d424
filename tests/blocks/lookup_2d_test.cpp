// Lookup2D: bilinear and nearest interpolation against an independent reference along a
// Lissajous path through (and beyond) the grid, clip and linear extrapolation, the breakpoints
// of either axis located by zero crossings to 1e-8, a snapshot continuation, parameter errors.
#include "blocksim/blocks/lookup_2d.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "continuation_support.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const std::vector<double> kRows{-1.0, 0.0, 1.2};
const std::vector<double> kCols{-0.8, 0.1, 0.5, 1.0};
const std::vector<std::vector<double>> kTable{
    {1.0, 2.0, -1.0, 0.5}, {0.0, 3.0, 1.0, -2.0}, {2.5, -0.5, 0.0, 1.0}};

// Independent reference: the cell by search, then the bilinear formula; per axis clipped to the
// grid or continued from the end cell.
double bilinear_ref(double u1, double u2, bool extrapolate) {
  auto locate = [&](const std::vector<double>& bp, double& u) {
    if (!extrapolate) u = std::clamp(u, bp.front(), bp.back());
    std::size_t i = 0;
    while (i + 2 < bp.size() && u >= bp[i + 1]) ++i;
    return i;
  };
  const std::size_t i = locate(kRows, u1), j = locate(kCols, u2);
  const double a = (u1 - kRows[i]) / (kRows[i + 1] - kRows[i]);
  const double b = (u2 - kCols[j]) / (kCols[j + 1] - kCols[j]);
  return (1 - a) * (1 - b) * kTable[i][j] + (1 - a) * b * kTable[i][j + 1] +
         a * (1 - b) * kTable[i + 1][j] + a * b * kTable[i + 1][j + 1];
}

std::size_t nearest_index(const std::vector<double>& bp, double u) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < bp.size(); ++i)
    if (std::fabs(u - bp[i]) <= std::fabs(u - bp[best])) best = i;
  return best;
}

// u1 = 1.6 sin(t), u2 = 1.2 cos(0.7 t): the path leaves the grid on every side.
double u1_of(double t) { return 1.6 * std::sin(t); }
double u2_of(double t) { return 1.2 * std::cos(0.7 * t); }

Diagram path_through(const char* method, const char* extrapolation) {
  Diagram d;
  d.add("Sine", "s1", {{"amplitude", 1.6}});
  d.add("Sine", "s2", {{"amplitude", 1.2}, {"frequency", 0.7}, {"phase", M_PI / 2}});
  d.add("Lookup2D", "lut",
        {{"row_breakpoints", kRows},
         {"column_breakpoints", kCols},
         {"table", kTable},
         {"method", method},
         {"extrapolation", extrapolation}});
  d.add("Integrator", "i");
  d.connect("s1.y", "lut.u1");
  d.connect("s2.y", "lut.u2");
  d.connect("lut.y", "i.u");
  return d;
}

// Every event of the lookup is on a switching point of one of the axes, to 1e-8.
void expect_events_on(const Result& r, const std::vector<double>& rows,
                      const std::vector<double>& cols) {
  int n = 0;
  for (const auto& e : r.events) {
    if (e.block != "lut") continue;
    ++n;
    const bool row = e.what.find("row") != std::string::npos;
    const double u = row ? u1_of(e.t) : u2_of(e.t);
    double gap = kInfinity;
    for (double p : row ? rows : cols) gap = std::min(gap, std::fabs(u - p));
    EXPECT_LT(gap, 1e-8) << e.what << " at t = " << e.t;
  }
  EXPECT_GT(n, 10);
}

}  // namespace

TEST(Lookup2D, BilinearAgainstReferenceBothExtrapolations) {
  for (const char* ex : {"clip", "linear"}) {
    const Result r =
        simulate(path_through("linear", ex), continuation_test::tight_off_events(12.0));
    const auto y = r.column("lut.y");
    const bool lin = std::string(ex) == "linear";
    for (std::size_t i = 0; i < r.t.size(); ++i)
      EXPECT_NEAR(y[i], bilinear_ref(u1_of(r.t[i]), u2_of(r.t[i]), lin), 1e-9)
          << ex << ", t = " << r.t[i];
    expect_events_on(r, kRows, kCols);
  }
}

TEST(Lookup2D, NearestJumpsAtTheMidpoints) {
  const Result r =
      simulate(path_through("nearest", "clip"), continuation_test::tight_off_events(12.0));
  const auto y = r.column("lut.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double want =
        kTable[nearest_index(kRows, u1_of(r.t[i]))][nearest_index(kCols, u2_of(r.t[i]))];
    EXPECT_EQ(y[i], want) << "t = " << r.t[i];
  }
  expect_events_on(r, {-0.5, 0.6}, {-0.35, 0.3, 0.75});
}

TEST(Lookup2D, ExactAtTheGridPoints) {
  for (std::size_t i = 0; i < kRows.size(); ++i)
    for (std::size_t j = 0; j < kCols.size(); ++j) {
      Diagram d;
      d.add("Constant", "a", {{"value", {kRows[i]}}});
      d.add("Constant", "b", {{"value", {kCols[j]}}});
      d.add("Lookup2D", "lut",
            {{"row_breakpoints", kRows}, {"column_breakpoints", kCols}, {"table", kTable}});
      d.connect("a.y", "lut.u1");
      d.connect("b.y", "lut.u2");
      SimOptions o;
      o.t_end = 1.0;
      EXPECT_EQ(simulate(d, o).column("lut.y").back(), kTable[i][j]) << i << ", " << j;
    }
}

TEST(Lookup2D, SnapshotContinuationMatchesTheWholeRun) {
  for (const char* method : {"linear", "nearest"}) {
    const auto s = continuation_test::split_at(path_through(method, "clip"),
                                               continuation_test::tight_off_events(8.0, 0.05), 3.1);
    EXPECT_LT(continuation_test::gap(s, "i.y"), 1e-9) << method;
    EXPECT_LT(continuation_test::gap(s, "lut.y"), 1e-9) << method;
  }
}

TEST(Lookup2D, ParameterErrors) {
  Diagram d;
  const Json ok = {{"row_breakpoints", kRows}, {"column_breakpoints", kCols}, {"table", kTable}};
  Json p = ok;
  p["column_breakpoints"] = {0.0, 1.0, 1.0, 2.0};
  EXPECT_THROW_MSG(d.add("Lookup2D", "l", p), ParamError, "block \"l\" (type Lookup2D)",
                   "parameter \"column_breakpoints\": must be strictly increasing, but "
                   "column_breakpoints[2] = 1 follows column_breakpoints[1] = 1");
  p = ok;
  p["table"] = {{1.0, 2.0}, {3.0, 4.0}};
  EXPECT_THROW_MSG(d.add("Lookup2D", "l", p), ParamError,
                   "parameter \"table\": must be 3 x 4 (row_breakpoints x column_breakpoints), "
                   "got 2 x 2");
  p = ok;
  p["row_breakpoints"] = {1.0};
  EXPECT_THROW_MSG(d.add("Lookup2D", "l", p), ParamError,
                   "parameter \"row_breakpoints\": must have at least 2 breakpoints, got 1");
  p = ok;
  p["method"] = "nearest";
  p["extrapolation"] = "linear";
  EXPECT_THROW_MSG(d.add("Lookup2D", "l", p), ParamError,
                   "parameter \"extrapolation\": nearest interpolation is always clipped");
  EXPECT_THROW_MSG(d.add("Lookup2D", "l", {{"row_breakpoints", kRows}}), ParamError,
                   "missing required parameter");
}

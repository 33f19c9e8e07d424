// FromTable: linear and zoh interpolation with hold, linear and zero extrapolation against an
// independent reference, each time a time event, a two-column table, the same table from a CSV
// file, hostile files refused with the line named, a snapshot continuation, parameter errors.
#include "blocksim/blocks/from_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "continuation_support.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const std::vector<double> kTime{0.5, 1.0, 1.6, 2.5};
const std::vector<double> kA{1.0, -1.0, 2.0, 0.5};
const std::vector<double> kB{0.0, 3.0, 3.0, -2.0};

// Independent reference for column v.
double ref(const std::vector<double>& v, double t, const std::string& interp,
           const std::string& ex) {
  const std::size_t n = kTime.size();
  if (t < kTime[0] || t >= kTime[n - 1]) {
    if (ex == "zero") return 0.0;
    if (ex == "hold" || interp == "zoh") return t < kTime[0] ? v[0] : v[n - 1];
    const std::size_t i = t < kTime[0] ? 0 : n - 2;
    return v[i] + (v[i + 1] - v[i]) * (t - kTime[i]) / (kTime[i + 1] - kTime[i]);
  }
  std::size_t i = 0;
  while (t >= kTime[i + 1]) ++i;
  if (interp == "zoh") return v[i];
  return v[i] + (v[i + 1] - v[i]) * (t - kTime[i]) / (kTime[i + 1] - kTime[i]);
}

Json two_columns() {
  Json rows = Json::array();
  for (std::size_t i = 0; i < kTime.size(); ++i) rows.push_back({kA[i], kB[i]});
  return rows;
}

SimOptions grid() {
  SimOptions o;
  o.t_end = 3.5;
  for (int k = 0; k <= 350; ++k) o.output_times.push_back(0.01 * k + 0.0013);
  o.output_times.pop_back();
  return o;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("blocksim_from_table_" + name);
  std::ofstream(path) << text;
  return path.string();
}

void expect_table(const Result& r, const std::string& interp, const std::string& ex) {
  const auto a = r.column("ft.y", 0), b = r.column("ft.y", 1);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(a[i], ref(kA, r.t[i], interp, ex), 1e-13)
        << interp << "/" << ex << " t = " << r.t[i];
    EXPECT_NEAR(b[i], ref(kB, r.t[i], interp, ex), 1e-13)
        << interp << "/" << ex << " t = " << r.t[i];
  }
}

}  // namespace

TEST(FromTable, InterpolationsAndExtrapolationsAgainstReference) {
  for (const char* interp : {"linear", "zoh"})
    for (const char* ex : {"hold", "linear", "zero"}) {
      Diagram d;
      d.add("FromTable", "ft",
            {{"time", kTime},
             {"values", two_columns()},
             {"interpolation", interp},
             {"extrapolation", ex}});
      const Result r = simulate(d, grid());
      expect_table(r, interp, ex);
      ASSERT_EQ(r.events.size(), kTime.size()) << interp << "/" << ex;
      for (std::size_t i = 0; i < kTime.size(); ++i) EXPECT_EQ(r.events[i].t, kTime[i]);
    }
}

TEST(FromTable, ExactRowsAtTheTimesAndAFlatColumn) {
  Diagram d;
  d.add("FromTable", "ft", {{"time", kTime}, {"values", kA}});  // flat: one value per time
  SimOptions o;
  o.t_end = 3.0;
  o.output_times = kTime;
  const auto y = simulate(d, o).column("ft.y");
  EXPECT_EQ(y, kA);
}

TEST(FromTable, CsvFileGivesTheSameSignal) {
  std::string text = "t, a ,b\n";
  for (std::size_t i = 0; i < kTime.size(); ++i)
    text += std::to_string(kTime[i]) + "," + std::to_string(kA[i]) + ", " + std::to_string(kB[i]) +
            "\r\n";
  Diagram d;
  d.add("FromTable", "ft", {{"file", temp_file("ok.csv", text + "\n")}});
  expect_table(simulate(d, grid()), "linear", "hold");
}

TEST(FromTable, HostileFilesAreRefusedNamingTheLine) {
  Diagram d;
  auto add = [&](const std::string& name, const std::string& text) {
    d.add("FromTable", "ft", {{"file", temp_file(name, text)}});
  };
  EXPECT_THROW_MSG(d.add("FromTable", "ft", {{"file", "/nonexistent/x.csv"}}), ParamError,
                   "parameter \"file\": cannot read \"/nonexistent/x.csv\": No such file");
  EXPECT_THROW_MSG(add("empty.csv", ""), ParamError, "is empty (no header row)");
  EXPECT_THROW_MSG(add("short.csv", "t,a\n0,1\n1\n"), ParamError,
                   "line 3: has 1 fields, the header 2");
  EXPECT_THROW_MSG(add("nan.csv", "t,a\n0,1\n1,abc\n"), ParamError,
                   "line 3: field 2 (\"abc\") is not a finite number");
  EXPECT_THROW_MSG(add("inf.csv", "t,a\n0,1\n1,1e999\n"), ParamError, "line 3: field 2");
  EXPECT_THROW_MSG(add("header.csv", "0,1\n1,2\n"), ParamError, "the header must be t,name1");
  EXPECT_THROW_MSG(add("dup.csv", "t,a,a\n0,1,2\n1,2,3\n"), ParamError,
                   "line 1: a column name appears twice");
  EXPECT_THROW_MSG(
      add("order.csv", "t,a\n0,1\n2,2\n1,3\n"), ParamError,
      "parameter \"file\": must be strictly increasing, but file[2] = 1 follows file[1] = 2");
  EXPECT_THROW_MSG(add("binary.csv", std::string("t,a\n0,\0\x01\xff\n", 10)), ParamError,
                   "line 2: field 2");
}

TEST(FromTable, SnapshotContinuationMatchesTheWholeRun) {
  Diagram d;
  d.add("FromTable", "ft", {{"time", kTime}, {"values", two_columns()}, {"interpolation", "zoh"}});
  d.add("Integrator", "i", {{"x0", {0.0, 0.0}}});
  d.connect("ft.y", "i.u");
  SimOptions o = grid();
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const auto s = continuation_test::split_at(d, o, 1.2);
  EXPECT_LT(continuation_test::gap(s, "i.y", 0), 1e-9);
  EXPECT_LT(continuation_test::gap(s, "i.y", 1), 1e-9);
  const Result& whole = s.whole;
  // zoh: the integral is exact at the end: sum of rows times durations, then held.
  double area = 0.0;
  for (std::size_t i = 0; i + 1 < kTime.size(); ++i) area += kA[i] * (kTime[i + 1] - kTime[i]);
  area += kA[0] * kTime[0] + kA.back() * (o.output_times.back() - kTime.back());
  EXPECT_NEAR(whole.column("i.y", 0).back(), area, 1e-9);
}

TEST(FromTable, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(
      d.add("FromTable", "ft", {{"time", {0.0, 1.0}}, {"values", {{1.0}, {2.0}, {3.0}}}}),
      ParamError, "block \"ft\" (type FromTable)",
      "parameter \"values\": must have one row per time (2), got 3 x 1");
  EXPECT_THROW_MSG(d.add("FromTable", "ft", {{"time", {0.0, 0.0}}, {"values", {1.0, 2.0}}}),
                   ParamError, "parameter \"time\": must be strictly increasing, but time[1] = 0");
  EXPECT_THROW_MSG(
      d.add("FromTable", "ft", {{"time", {0.0, 1.0}}, {"values", {1.0, 2.0}}, {"file", "x.csv"}}),
      ParamError, "give either file or time and values, not both");
  EXPECT_THROW_MSG(d.add("FromTable", "ft", Json::object()), ParamError,
                   "parameter \"time\": must have at least 2 breakpoints, got 0");
}

// Case tables: parse_values, grid/zip/product, distributions, sampling and CSV case files.
#include "blocksim/ensemble/cases.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "blocksim/ensemble/random.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {
double rel(double x, double ref) { return std::fabs(x - ref) / std::fabs(ref); }
Distribution dist(const std::string& s) { return parse_distribution(s); }
}  // namespace

TEST(CasesValues, RangeMatchesNumpyLinspace) {
  // numpy.linspace(12, 22, 101): element 37 and the exact endpoints.
  const auto v = parse_values(" 12:22:101 ");
  ASSERT_EQ(v.size(), 101u);
  EXPECT_EQ(v[0].get<double>(), 12.0);
  EXPECT_EQ(v[1].get<double>(), 12.1);
  EXPECT_EQ(v[37].get<double>(), 15.7);
  EXPECT_EQ(v[100].get<double>(), 22.0);
  // numpy.linspace(0, 1, 7), bit for bit.
  const double ref[] = {0.0, 0.16666666666666666, 0.3333333333333333,
                        0.5, 0.6666666666666666,  0.8333333333333333,
                        1.0};
  const auto w = parse_values("0:1:7");
  ASSERT_EQ(w.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(w[k].get<double>(), ref[k]) << k;
  EXPECT_EQ(parse_values("1:-1:3"), (std::vector<Json>{1.0, 0.0, -1.0}));
  EXPECT_EQ(parse_values("5:9:1"), std::vector<Json>{5.0});
  EXPECT_EQ(parse_values("2.6e-6 : 3.9e-6 : 2"), (std::vector<Json>{2.6e-6, 3.9e-6}));
}

TEST(CasesValues, ListsScalarsAndExpressions) {
  EXPECT_EQ(parse_values("[12, 14.5, 16]"), (std::vector<Json>{12, 14.5, 16}));
  const auto nested = parse_values("[[1,2,1],[1,3,3,1]]");
  ASSERT_EQ(nested.size(), 2u);
  EXPECT_EQ(nested[1], Json::parse("[1,3,3,1]"));
  EXPECT_EQ(parse_values("5"), std::vector<Json>{5});
  EXPECT_TRUE(parse_values("5")[0].is_number_integer());
  EXPECT_EQ(parse_values("-1.5e3"), std::vector<Json>{-1500.0});
  EXPECT_EQ(parse_values(" 2*Kp "), std::vector<Json>{"2*Kp"});
  EXPECT_EQ(parse_values("[\"Kp\", 3]"), (std::vector<Json>{"Kp", 3}));
  // One value reads as run's --set reads it: JSON, else the text (for a text parameter).
  EXPECT_EQ(parse_values("none"), std::vector<Json>{"none"});
  EXPECT_EQ(parse_values("\"+-\""), std::vector<Json>{"+-"});
  EXPECT_EQ(parse_values("true"), std::vector<Json>{true});
  EXPECT_EQ(parse_values("[\"u > 0 ? 1 : -1\"]"), std::vector<Json>{"u > 0 ? 1 : -1"});
  EXPECT_THROW_MSG(parse_values("null"), ParamError, "null");
}

TEST(CasesValues, MalformedRefused) {
  EXPECT_THROW_MSG(parse_values("1:2"), ParamError, "\"1:2\"", "three parts", "start:stop:count");
  EXPECT_THROW_MSG(parse_values("1:2:3:4"), ParamError, "three parts, got 4");
  EXPECT_THROW_MSG(parse_values("1:2:0"), ParamError, "whole number >= 1");
  EXPECT_THROW_MSG(parse_values("1:2:2.5"), ParamError, "whole number >= 1");
  EXPECT_THROW_MSG(parse_values("a:b:c"), ParamError, "start \"a\" is not a finite number");
  EXPECT_THROW_MSG(parse_values("1:inf:3"), ParamError, "stop \"inf\"");
  EXPECT_THROW_MSG(parse_values("1::3"), ParamError, "stop \"\"");
  EXPECT_THROW_MSG(parse_values("1:2:1e12"), ParamError, "exceeds the limit of 100000000");
  EXPECT_THROW_MSG(parse_values("[1,"), ParamError, "not a valid JSON list");
  EXPECT_THROW_MSG(parse_values("[]"), ParamError, "empty");
  EXPECT_THROW_MSG(parse_values("[1, null]"), ParamError, "null");
  EXPECT_THROW_MSG(parse_values(""), ParamError, "empty", "Hint:");
  EXPECT_THROW_MSG(parse_values("   "), ParamError, "empty");
}

TEST(CasesTable, GridOrderAndSize) {
  const auto t = grid({{"a", {1, 2}}, {"b", {10, 20, 30}}});
  EXPECT_EQ(t.names, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(t.size(), 6u);
  const int expect[6][2] = {{1, 10}, {1, 20}, {1, 30}, {2, 10}, {2, 20}, {2, 30}};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(t.rows[i][0], expect[i][0]) << i;
    EXPECT_EQ(t.rows[i][1], expect[i][1]) << i;
  }
  EXPECT_EQ(grid({{"x", parse_values("0:1:5")}, {"y", {1}}, {"z", {1, 2, 3}}}).size(), 15u);
  EXPECT_EQ(grid({}).size(), 0u);
  EXPECT_THROW_MSG(grid({{"a", {1}}, {"a", {2}}}), ParamError, "grid: parameter \"a\"", "twice");
  EXPECT_THROW_MSG(grid({{"a", {}}}), ParamError, "\"a\"", "no values");
  EXPECT_THROW_MSG(grid({{"", {1}}}), ParamError, "empty");
}

TEST(CasesTable, GridLimitCheckedBeforeAllocating) {
  // 4 axes of 1000 values: 1e12 cases would need terabytes; refused up front.
  std::vector<Json> big(1000, 1.0);
  EXPECT_THROW_MSG(grid({{"a", big}, {"b", big}, {"c", big}, {"d", big}}), ParamError,
                   "more than 100000000 cases");
}

TEST(CasesTable, ZipBroadcastAndMismatch) {
  const auto t = zip({{"a", {1, 2, 3}}, {"b", {7}}, {"c", {4, 5, 6}}});
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.rows[2], (std::vector<Json>{3, 7, 6}));
  EXPECT_EQ(t.rows[0], (std::vector<Json>{1, 7, 4}));
  EXPECT_EQ(zip({{"a", {1}}, {"b", {2}}}).size(), 1u);
  EXPECT_THROW_MSG(zip({{"a", {1, 2, 3}}, {"b", {1, 2}}}), ParamError, "zip: parameter \"b\"",
                   "2 values", "\"a\" has 3");
}

TEST(CasesTable, Product) {
  const auto a = zip({{"x", {1, 2}}, {"y", {3, 4}}});
  const auto b = grid({{"z", {5, 6, 7}}});
  const auto t = product(a, b);
  EXPECT_EQ(t.names, (std::vector<std::string>{"x", "y", "z"}));
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t.rows[0], (std::vector<Json>{1, 3, 5}));
  EXPECT_EQ(t.rows[2], (std::vector<Json>{1, 3, 7}));
  EXPECT_EQ(t.rows[3], (std::vector<Json>{2, 4, 5}));
  EXPECT_EQ(product(CaseTable{}, b).rows, b.rows);
  EXPECT_EQ(product(a, CaseTable{}).names, a.names);
  EXPECT_THROW_MSG(product(a, a), ParamError, "\"x\"", "twice");
  const auto big = grid({{"p", std::vector<Json>(20000, 1)}});
  const auto big2 = grid({{"q", std::vector<Json>(20000, 1)}});
  EXPECT_THROW_MSG(product(big, big2), ParamError, "more than 100000000 cases");
}

TEST(DistributionParse, FormsAndRoundTrip) {
  const auto u = dist(" uniform( 2.6e-6 ,3.9e-6 ) ");
  EXPECT_EQ(u.kind, Distribution::Kind::Uniform);
  EXPECT_EQ(u.a, 2.6e-6);
  EXPECT_EQ(u.b, 3.9e-6);
  const auto t = dist("truncnormal(1, 0.5, 0, 2)");
  EXPECT_EQ(t.kind, Distribution::Kind::TruncatedNormal);
  EXPECT_EQ(t.lo, 0.0);
  EXPECT_EQ(t.hi, 2.0);
  EXPECT_EQ(dist("loguniform(1e-3, 1)").kind, Distribution::Kind::LogUniform);
  for (const char* s : {"uniform(0.1, 0.30000000000000004)", "normal(1, 0.1)",
                        "loguniform(1e-3, 1)", "truncnormal(1, 0.5, 0, 2)"}) {
    const auto d = dist(s);
    const auto e = dist(d.to_string());
    EXPECT_EQ(e.kind, d.kind);
    EXPECT_EQ(e.a, d.a);
    EXPECT_EQ(e.b, d.b);
    EXPECT_EQ(e.lo, d.lo);
    EXPECT_EQ(e.hi, d.hi);
  }
  EXPECT_EQ(dist("normal(1, 0.1)").to_string(), "normal(1, 0.10000000000000001)");
}

TEST(DistributionParse, Errors) {
  EXPECT_THROW_MSG(dist("gauss(1, 2)"), ParamError, "\"gauss(1, 2)\"", "unknown distribution",
                   "Hint:");
  EXPECT_THROW_MSG(dist("normal 1, 2"), ParamError, "name(arguments)");
  EXPECT_THROW_MSG(dist("normal(1, 2"), ParamError, "name(arguments)");
  EXPECT_THROW_MSG(dist("normal(1)"), ParamError, "takes 2 arguments, got 1");
  EXPECT_THROW_MSG(dist("truncnormal(0, 1, 2)"), ParamError, "takes 4 arguments, got 3");
  EXPECT_THROW_MSG(dist("normal(1, x)"), ParamError, "\"x\" is not a finite number");
  EXPECT_THROW_MSG(dist("normal(1, inf)"), ParamError, "\"inf\" is not a finite number");
  EXPECT_THROW_MSG(dist("normal(nan, 1)"), ParamError, "not a finite number");
  EXPECT_THROW_MSG(dist("normal(1, )"), ParamError, "\"\" is not a finite number");
  EXPECT_THROW_MSG(dist("normal(1, 0)"), ParamError, "standard deviation must be > 0");
  EXPECT_THROW_MSG(dist("normal(1, -0.1)"), ParamError, "standard deviation must be > 0");
  EXPECT_THROW_MSG(dist("uniform(2, 1)"), ParamError, "lower bound must be below");
  EXPECT_THROW_MSG(dist("uniform(1, 1)"), ParamError, "lower bound must be below");
  EXPECT_THROW_MSG(dist("uniform(-1e308, 1e308)"), ParamError, "overflows");
  EXPECT_THROW_MSG(dist("loguniform(0, 1)"), ParamError, "must be > 0");
  EXPECT_THROW_MSG(dist("loguniform(-1, 1)"), ParamError, "must be > 0");
  EXPECT_THROW_MSG(dist("truncnormal(0, 1, 2, 1)"), ParamError, "lo < hi");
  EXPECT_THROW_MSG(dist("truncnormal(0, 1, 40, 41)"), ParamError, "negligible");
  EXPECT_THROW_MSG(dist("truncnormal(0, 1, -41, -40)"), ParamError, "negligible");
  EXPECT_THROW_MSG(dist("truncnormal(0, 1, 0.5, 0.5000000000000001)"), ParamError, "negligible");
}

TEST(DistributionQuantile, MatchesScipy) {
  // scipy.stats 1.17: uniform, norm, loguniform, truncnorm(.ppf) with loc/scale.
  const struct {
    const char* d;
    double u, x;
  } ref[] = {{"uniform(2.6e-6, 3.9e-6)", 0.3, 2.99e-06},
             {"normal(1, 0.1)", 0.975, 1.1959963984540054},
             {"normal(1, 0.1)", 1e-10, 0.36386590975959443},
             {"loguniform(1e-3, 1)", 0.25, 0.005623413251903492},
             {"loguniform(1e-3, 1)", 0.9, 0.5011872336272724},
             {"truncnormal(1, 0.5, 0, 2)", 0.1, 0.4079837666530475},
             {"truncnormal(1, 0.5, 0, 2)", 0.9, 1.592016233346953},
             {"truncnormal(0, 1, 8, 9)", 0.5, 8.08488889901817},
             {"truncnormal(0, 1, 8, 9)", 0.01, 8.001237199059593},
             {"truncnormal(0, 1, -9, -8)", 0.5, -8.08488889901817},
             {"truncnormal(10, 2, 11, 30)", 0.3, 11.57170961153005}};
  for (const auto& r : ref)
    EXPECT_LT(rel(dist(r.d).quantile(r.u), r.x), 1e-12) << r.d << " " << r.u;
  EXPECT_THROW_MSG(dist("normal(0, 1)").quantile(0.0), ParamError, "u in (0, 1)");
  EXPECT_THROW(dist("normal(0, 1)").quantile(1.0), ParamError);
  EXPECT_THROW(dist("normal(0, 1)").quantile(std::nan("")), ParamError);
}

TEST(SamplingRandom, ReproducibleAndGolden) {
  const std::vector<std::pair<std::string, Distribution>> dims = {{"k", dist("normal(1, 0.1)")},
                                                                  {"c", dist("uniform(2, 3)")}};
  const auto t = sample(dims, 50, 1);
  EXPECT_EQ(t.names, (std::vector<std::string>{"k", "c"}));
  ASSERT_EQ(t.size(), 50u);
  EXPECT_EQ(sample(dims, 50, 1).rows, t.rows);
  EXPECT_NE(sample(dims, 50, 2).rows, t.rows);
  // Python reimplementation of Rng (see random_test.cpp) + scipy.stats ppf, case by case.
  const double golden[2][2] = {{1.053282267825249, 2.520436619938857},
                               {1.0186836790747593, 2.3913286020419044}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_LT(rel(t.rows[i][j].get<double>(), golden[i][j]), 1e-13);
}

TEST(SamplingLatinHypercube, GoldenAndStrata) {
  const std::vector<std::pair<std::string, Distribution>> dims = {{"u", dist("uniform(0, 1)")},
                                                                  {"z", dist("normal(0, 1)")}};
  // Python: Fisher-Yates permutations [0,1,3,4,2] and [0,2,4,1,3] for seed 1, then scipy ppf.
  const auto t = sample(dims, 5, 1, Sampling::LatinHypercube);
  const double u[] = {0.13943568331199233, 0.22871440734888723, 0.6142090432138425,
                      0.8762368893381236, 0.5734304969537201};
  const double z[] = {-1.1085167417172892, 0.05012015874437188, 2.016161508157083,
                      -0.7854626211690572, 0.5194370134910499};
  for (int i = 0; i < 5; ++i) {
    EXPECT_LT(rel(t.rows[i][0].get<double>(), u[i]), 1e-13) << i;
    EXPECT_LT(rel(t.rows[i][1].get<double>(), z[i]), 1e-13) << i;
  }
  // Every stratum [k/n, (k+1)/n) holds exactly one case per dimension (uniform(0,1): x = u).
  for (long n : {1L, 7L, 1000L, 4099L}) {
    const auto s = sample({{"a", dist("uniform(0, 1)")}, {"b", dist("uniform(0, 1)")}}, n, 42,
                          Sampling::LatinHypercube);
    for (int j = 0; j < 2; ++j) {
      std::vector<int> hits(static_cast<std::size_t>(n), 0);
      for (const auto& row : s.rows) {
        const double x = row[j].get<double>();
        ASSERT_GT(x, 0.0);
        ASSERT_LT(x, 1.0);
        long k = static_cast<long>(x * static_cast<double>(n));
        while (k > 0 && x < static_cast<double>(k) / n) --k;
        while (k + 1 < n && x >= static_cast<double>(k + 1) / n) ++k;
        ++hits[static_cast<std::size_t>(k)];
      }
      EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), n) << n;
    }
  }
}

TEST(SamplingRandom, NormalMomentsAndTruncationBounds) {
  const long n = 20000;
  const auto t = sample({{"x", dist("normal(3, 0.5)")}}, n, 2024);
  double sum = 0, sq = 0;
  for (const auto& row : t.rows) sum += row[0].get<double>();
  const double mean = sum / n;
  for (const auto& row : t.rows) sq += std::pow(row[0].get<double>() - mean, 2);
  const double sd = std::sqrt(sq / (n - 1));
  EXPECT_NEAR(mean, 3.0, 5 * 0.5 / std::sqrt(n));            // 5 standard errors
  EXPECT_NEAR(sd, 0.5, 5 * 0.5 / std::sqrt(2.0 * (n - 1)));  // 5 standard errors of s
  for (auto method : {Sampling::Random, Sampling::LatinHypercube}) {
    const auto tn =
        sample({{"a", dist("truncnormal(1, 2, 0.5, 1.5)")}, {"b", dist("truncnormal(0, 1, 6, 7)")}},
               5000, 9, method);
    for (const auto& row : tn.rows) {
      EXPECT_GE(row[0].get<double>(), 0.5);
      EXPECT_LE(row[0].get<double>(), 1.5);
      EXPECT_GE(row[1].get<double>(), 6.0);
      EXPECT_LE(row[1].get<double>(), 7.0);
    }
  }
}

TEST(SamplingRandom, LimitsAndNames) {
  const std::vector<std::pair<std::string, Distribution>> dims = {{"k", dist("normal(0, 1)")}};
  EXPECT_THROW_MSG(sample(dims, 0, 1), ParamError, "[1, 100000000]", "got 0");
  EXPECT_THROW_MSG(sample(dims, 100000001, 1), ParamError, "got 100000001");
  EXPECT_THROW_MSG(sample({}, 10, 1), ParamError, "no distributions");
  EXPECT_THROW_MSG(sample({{"k", dist("normal(0, 1)")}, {"k", dist("normal(0, 1)")}}, 10, 1),
                   ParamError, "\"k\"", "twice");
}

TEST(CasesCsv, GoodText) {
  const auto t = parse_case_csv(
      "# sweep of the motor\n"
      "\"Kp\" , Ki,tau\r\n"
      "\n"
      "1, 2.5 ,3e-3\r\n"
      "  # a comment between rows\n"
      "  -4,+5,6\n",
      "mem.csv");
  EXPECT_EQ(t.names, (std::vector<std::string>{"Kp", "Ki", "tau"}));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.rows[0], (std::vector<Json>{1.0, 2.5, 3e-3}));
  EXPECT_EQ(t.rows[1], (std::vector<Json>{-4.0, 5.0, 6.0}));
}

TEST(CasesCsv, ErrorsNameTheLine) {
  EXPECT_THROW_MSG(parse_case_csv("a,b\n1,2\n# c\n3\n", "f.csv"), ParamError,
                   "f.csv:4:", "1 values but 2 columns");
  EXPECT_THROW_MSG(parse_case_csv("a,b\n1,2,3\n", "f.csv"), ParamError, "f.csv:2:", "3 values");
  // Text in double quotes and true/false are values (for text and boolean parameters).
  const auto text = parse_case_csv("aw,flag,k\n\"none\",true,1\n\"+-\", false ,2\n", "f.csv");
  EXPECT_EQ(text.rows[0], (std::vector<Json>{"none", true, 1.0}));
  EXPECT_EQ(text.rows[1], (std::vector<Json>{"+-", false, 2.0}));
  EXPECT_THROW_MSG(parse_case_csv("a\nnone\n", "f.csv"), ParamError,
                   "f.csv:2:", "text in double quotes");
  EXPECT_THROW_MSG(parse_case_csv("a\n\"unclosed\n", "f.csv"), ParamError, "f.csv:2:");
  EXPECT_THROW_MSG(parse_case_csv("a,b\n1,x\n", "f.csv"), ParamError, "f.csv:2: parameter \"b\"",
                   "\"x\" is not a finite number");
  EXPECT_THROW_MSG(parse_case_csv("a,b\n1,\n", "f.csv"), ParamError, "f.csv:2:", "\"\" is not");
  EXPECT_THROW_MSG(parse_case_csv("a,b\n1,nan\n", "f.csv"), ParamError, "f.csv:2:", "\"nan\"");
  EXPECT_THROW_MSG(parse_case_csv("\n# x\na,a\n1,2\n", "f.csv"), ParamError,
                   "f.csv:3: parameter \"a\"", "column 2 repeats the name");
  EXPECT_THROW_MSG(parse_case_csv("a,\"\"\n1,2\n", "f.csv"), ParamError,
                   "f.csv:1:", "column 2 has an empty name");
  EXPECT_THROW_MSG(parse_case_csv("a,,b\n1,2,3\n", "f.csv"), ParamError, "column 2 has an empty");
  EXPECT_THROW_MSG(parse_case_csv("# only\n\n", "f.csv"), ParamError, "f.csv: no header row");
  EXPECT_THROW_MSG(parse_case_csv("a,b\n", "f.csv"), ParamError, "f.csv:1:", "no cases");
}

TEST(CasesCsv, LimitsRefused) {
  std::string wide;
  for (int j = 0; j <= 10000; ++j) wide += (j ? ",c" : "c") + std::to_string(j);
  EXPECT_THROW_MSG(parse_case_csv(wide + "\n", "w.csv"), ParamError,
                   "w.csv:1:", "10001 columns exceeds the limit of 10000");
  std::string tall = "a\n";
  tall.reserve(2 * 10000002 + 2);
  for (int i = 0; i <= 10000000; ++i) tall += "1\n";
  EXPECT_THROW_MSG(parse_case_csv(tall, "t.csv"), ParamError, "t.csv: more than 10000000");
  // A sparse file one byte over 256 MiB: refused from its size, before it is read.
  const std::string big = ::testing::TempDir() + "blocksim_cases_big.csv";
  { std::ofstream(big) << "a\n1\n"; }
  std::filesystem::resize_file(big, (256u << 20) + 1);
  EXPECT_THROW_MSG(read_case_csv(big), ParamError,
                   "has 268435457 bytes, more than the limit of 268435456");
  std::filesystem::remove(big);
}

TEST(CasesCsv, ReadsFiles) {
  const auto t = read_case_csv(BLOCKSIM_SOURCE_DIR "/tests/ensemble/data/cases.csv");
  EXPECT_EQ(t.names, (std::vector<std::string>{"Kp", "Ki"}));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.rows[2], (std::vector<Json>{3.0, 0.25}));
  EXPECT_THROW_MSG(read_case_csv("/nonexistent/cases.csv"), ParamError, "cannot read case file",
                   "/nonexistent/cases.csv");
  EXPECT_THROW_MSG(read_case_csv(BLOCKSIM_SOURCE_DIR "/tests/ensemble/data/bad_cases.csv"),
                   ParamError, "bad_cases.csv:4:", "\"oops\" is not a finite number");
}

TEST(CasesCsv, OnlyRegularCsvFilesAreRead) {
  EXPECT_THROW_MSG(read_case_csv("/dev/zero"), ParamError, "not a regular file");
  EXPECT_THROW_MSG(read_case_csv(std::string(BLOCKSIM_SOURCE_DIR) + "/tests"), ParamError,
                   "not a regular file");
  EXPECT_THROW_MSG(read_case_csv("cases.parquet"), ParamError, "Parquet", "blocksim.sweep");
}

TEST(CasesValues, DeeplyNestedListsAreRefusedNotRecursedInto) {
  const std::string deep = std::string(100000, '[') + "1" + std::string(100000, ']');
  EXPECT_THROW_MSG(parse_values(deep), ParamError, "not a valid JSON list");
}

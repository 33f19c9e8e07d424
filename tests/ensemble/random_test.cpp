// The specified generator and the portable math of blocksim::ensemble.
#include "blocksim/ensemble/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "blocksim/errors.hpp"

using namespace blocksim;

namespace {
double rel(double x, double ref) {
  return ref == 0 ? std::fabs(x) : std::fabs(x - ref) / std::fabs(ref);
}
}  // namespace

// Golden values from an independent Python reimplementation of SplitMix64 and xoshiro256**
// (integer arithmetic masked to 64 bits, following prng.di.unimi.it), run with python3.
TEST(RandomRng, SplitMix64MatchesReference) {
  std::uint64_t state = 1234567;  // Vigna's reference output starts 6457827717110365317
  EXPECT_EQ(splitmix64(state), 6457827717110365317ULL);
  EXPECT_EQ(splitmix64(state), 3203168211198807973ULL);
  EXPECT_EQ(splitmix64(state), 9817491932198370423ULL);
}

TEST(RandomRng, XoshiroGoldenSeed1) {
  Rng rng(1);
  const std::uint64_t expected[] = {12966619160104079557ULL, 9600361134598540522ULL,
                                    10590380919521690900ULL, 7218738570589545383ULL,
                                    12860671823995680371ULL};
  for (auto e : expected) EXPECT_EQ(rng.next(), e);
}

TEST(RandomRng, XoshiroGoldenSeed12345) {
  Rng rng(12345);
  const std::uint64_t expected[] = {13720838825685603483ULL, 2398916695208396998ULL,
                                    17770384849984869256ULL, 891717726879801395ULL,
                                    10241316046318454344ULL};
  for (auto e : expected) EXPECT_EQ(rng.next(), e);
}

TEST(RandomRng, UniformIsExactAndOpen) {
  Rng rng(1);
  EXPECT_EQ(rng.uniform(), 0.7029218331588506);  // same Python reimplementation
  EXPECT_EQ(rng.uniform(), 0.5204366199388569);
  EXPECT_EQ(rng.uniform(), 0.5741057000197226);
  Rng many(7);
  double lo = 1, hi = 0, sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = many.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  // The extremes of the mapping are inside (0, 1).
  EXPECT_GT((0 + 0.5) * 0x1.0p-52, 0.0);
  EXPECT_LT((static_cast<double>((~0ULL) >> 12) + 0.5) * 0x1.0p-52, 1.0);
  // Why >> 12: with 53 bits, (2^53 - 1) + 0.5 rounds to 2^53 and the top value is exactly 1.
  EXPECT_EQ((static_cast<double>((~0ULL) >> 11) + 0.5) * 0x1.0p-53, 1.0);
}

TEST(RandomMath, LogMatchesStdLog) {
  double worst = 0;
  for (double x = 1e-300; x < 1e300; x *= 1.0137)
    worst = std::max(worst, rel(portable_log(x), std::log(x)));
  for (double x = 0.5; x < 2.0; x += 1.0 / 4099)
    worst = std::max(worst, rel(portable_log(x), std::log(x)));
  for (double d = 1e-17; d < 1e-3; d *= 1.7) {
    worst = std::max(worst, rel(portable_log(1 + d), std::log(1 + d)));
    worst = std::max(worst, rel(portable_log(1 - d), std::log(1 - d)));
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_EQ(portable_log(1.0), 0.0);
  EXPECT_EQ(portable_log(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(portable_log(-1.0)));
  EXPECT_EQ(portable_log(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_LT(rel(portable_log(tiny), std::log(tiny)), 1e-15);
  EXPECT_LT(rel(portable_log(3e-310), std::log(3e-310)), 1e-15);
}

TEST(RandomMath, ExpMatchesStdExp) {
  double worst = 0;
  for (double x = -708; x < 709.7; x += 0.0731)
    worst = std::max(worst, rel(portable_exp(x), std::exp(x)));
  for (double x = -1; x < 1; x += 1.0 / 8191)
    worst = std::max(worst, rel(portable_exp(x), std::exp(x)));
  EXPECT_LT(worst, 1e-15);
  EXPECT_EQ(portable_exp(0.0), 1.0);
  EXPECT_EQ(portable_exp(710.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(portable_exp(-746.0), 0.0);
  EXPECT_TRUE(std::isnan(portable_exp(std::nan(""))));
  // Subnormal results: within an ulp of the subnormal spacing.
  for (double x = -744; x < -708; x += 0.37)
    EXPECT_NEAR(portable_exp(x), std::exp(x), 2 * std::numeric_limits<double>::denorm_min()) << x;
}

TEST(RandomMath, NormalCdfMatchesErfc) {
  double worst = 0;
  for (double x = -5; x < 5; x += 1.0 / 512)
    worst = std::max(worst, rel(normal_cdf(x), 0.5 * std::erfc(-x / std::sqrt(2.0))));
  // erfc's argument -x/sqrt(2) carries a rounding error of x^2 eps relative, hence the margin.
  EXPECT_LT(worst, 1e-14);
}

TEST(RandomMath, NormalCdfMatchesHighPrecision) {
  // Phi(x) with 60-digit decimal arithmetic (Python decimal: the Taylor series of Phi for
  // |x| <= 6, Laplace's continued fraction beyond), rounded to double.
  const double ref[][2] = {{-37.0, 5.725571222524577e-300}, {-30.0, 4.906713927148187e-198},
                           {-20.0, 2.7536241186062337e-89}, {-10.0, 7.619853024160525e-24},
                           {-6.5, 4.016000583859118e-11},   {-5.5, 1.8989562465887718e-08},
                           {-3.0, 0.0013498980316300946},   {-1.0, 0.15865525393145705},
                           {-0.5, 0.3085375387259869},      {0.1, 0.539827837277029},
                           {0.7, 0.758036347776927},        {2.0, 0.9772498680518208},
                           {5.0, 0.9999997133484281},       {8.0, 0.9999999999999993},
                           {-0.6744, 0.2500285213729406},   {-5.6568, 7.711064856975553e-09}};
  for (const auto& r : ref) EXPECT_LT(rel(normal_cdf(r[0]), r[1]), 1e-14) << r[0];
  EXPECT_EQ(normal_cdf(-40.0), 0.0);
  EXPECT_EQ(normal_cdf(40.0), 1.0);
  EXPECT_EQ(normal_cdf(0.0), 0.5);
}

TEST(RandomMath, NormalQuantile) {
  // scipy.special.ndtri.
  const double ref[][2] = {
      {1e-300, -37.0470962993612}, {1e-100, -21.273453560965322}, {1e-20, -9.262340089798409},
      {1e-05, -4.264890793922825}, {0.02, -2.053748910631823},    {0.3, -0.5244005127080409},
      {0.6, 0.2533471031357997},   {0.975, 1.959963984540054},    {0.999999, 4.753424308817087}};
  for (const auto& r : ref) EXPECT_LT(rel(normal_quantile(r[0]), r[1]), 1e-14) << r[0];
  EXPECT_EQ(normal_quantile(0.5), 0.0);
  EXPECT_EQ(normal_quantile(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(normal_quantile(1.0), std::numeric_limits<double>::infinity());
  EXPECT_THROW(normal_quantile(-0.1), ParamError);
  EXPECT_THROW(normal_quantile(1.5), ParamError);
  EXPECT_THROW(normal_quantile(std::nan("")), ParamError);
}

TEST(RandomMath, QuantileInvertsCdf) {
  // Lower tail and centre: Phi is relative-accurate there, so the round trip is tight.
  for (double x = -37; x < 0.5; x += 0.0173)
    EXPECT_LT(std::fabs(normal_quantile(normal_cdf(x)) - x), 1e-14 * std::max(1.0, std::fabs(x)))
        << x;
}

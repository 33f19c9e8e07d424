// A specified random generator and portable distribution math for case generation.
//
// Everything here is defined bit for bit: the generator is integer arithmetic, and the math uses
// only IEEE-754 +, -, *, / and sqrt (correctly rounded on every conforming platform) plus exact
// bit manipulation, never the platform's libm. So a seed gives the same cases on every platform,
// compiler and C library (the library is built with -ffp-contract=off: no fused multiply-add).
#pragma once

#include <cstdint>

namespace blocksim {

// xoshiro256** 1.0 (Blackman & Vigna, https://prng.di.unimi.it/xoshiro256starstar.c).
// The state s[0..3] is seeded with four successive outputs of SplitMix64 started at `seed`:
//   z = (x += 0x9e3779b97f4a7c15); z = (z ^ z>>30) * 0xbf58476d1ce4e5b9;
//   z = (z ^ z>>27) * 0x94d049bb133111eb; return z ^ z>>31;
// SplitMix64 never yields four zeros in a row, so the state is never all zero.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  // result = rotl(s1 * 5, 7) * 9; t = s1 << 17; s2 ^= s0; s3 ^= s1; s1 ^= s2; s0 ^= s3;
  // s2 ^= t; s3 = rotl(s3, 45).
  std::uint64_t next();
  // ((next() >> 12) + 0.5) * 2^-52: 2^52 equally spaced values in the OPEN interval (0, 1), so
  // a quantile never sees 0 or 1. Exact in double: m + 0.5 needs 53 bits for m < 2^52. (With
  // >> 11 and 2^-53, m + 0.5 needs 54 bits: it would round, the top value to exactly 1.)
  double uniform();

 private:
  std::uint64_t s_[4];
};

// SplitMix64 (Steele, Lea & Flood; Vigna's splitmix64.c): advances `state` and returns the next
// output. Exposed so the seeding can be checked against the reference.
std::uint64_t splitmix64(std::uint64_t& state);

// Natural logarithm, fdlibm's e_log.c (Sun Microsystems): x = 2^k (1+f) with sqrt(2)/2 <= 1+f <
// sqrt(2), log(1+f) = 2s + s R(s^2) with s = f/(2+f), k ln2 split in two parts. Error < 1 ulp.
// IEEE semantics like std::log: log(0) = -inf, log(x<0) = NaN, log(inf) = inf.
double portable_log(double x);

// Exponential, fdlibm's e_exp.c: x = k ln2 + r with |r| <= ln2/2 (Cody-Waite, ln2 in two parts),
// exp(r) from a degree-5 Remez rational in r^2, then 2^k applied to the exponent bits. Error < 1
// ulp. Overflow gives inf and underflow 0 (subnormals in between), like std::exp.
double portable_exp(double x);

// Standard normal CDF Phi(x), W. J. Cody's ANORM (ACM TOMS 715, as in R's pnorm): rational
// approximations on |x| <= 0.67448975, <= sqrt(32) and beyond, times exp(-x^2/2) evaluated as
// exp(-xs^2/2) exp(-(x-xs)(x+xs)/2) with xs = trunc(16x)/16 so the square loses no digits. The
// lower tail is relative-accurate down to Phi(-37.5) ~ 1e-308 (0 below); Phi(x) for x > 0 is
// 1 - Phi(-x), so use normal_cdf(-x) for upper-tail probabilities.
double normal_cdf(double x);

// Inverse of Phi: Wichura's AS241 PPND16 (Appl. Statist. 37, 1988), relative accuracy ~1e-16:
// a rational in (p-1/2)^2 for |p-1/2| <= 0.425, else rationals in r = sqrt(-log(min(p, 1-p))).
// normal_quantile(0) = -inf and (1) = inf; p outside [0, 1] or NaN throws ParamError.
double normal_quantile(double p);

}  // namespace blocksim

// Case tables for parameter sweeps and Monte Carlo: grids, zipped lists, sampled distributions
// and CSV files. Sampling is specified exactly (random.hpp), so a seed gives the same cases on
// every platform. Every bad input throws ParamError saying what is wrong, with a hint.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/params.hpp"

namespace blocksim {

// Limits, checked before any allocation so a typo cannot exhaust memory.
constexpr long kMaxCases = 100000000;      // values of a range, rows of grid/product/sample
constexpr long kMaxCsvRows = 10000000;     // case rows of a CSV file
constexpr long kMaxCsvColumns = 10000;     // columns of a CSV file
constexpr long kMaxCsvBytes = 256L << 20;  // size of a CSV file (256 MiB)

// The memory an ensemble may claim for its case table and its results (bytes, estimated before
// anything is allocated; default 2 GiB): beyond it, a ParamError gives the count and the bytes.
// Raised by the user (CLI sweep --max-memory, Python sweep(max_memory=)); process-wide.
std::size_t ensemble_memory_budget();
void set_ensemble_memory_budget(std::size_t bytes);
// Throws ParamError when `rows` cases of `columns` values would exceed the budget.
void check_case_table_memory(std::size_t rows, std::size_t columns, const char* what);

// One column per parameter, one row per case; values are JSON: numbers, or arrays for
// array-valued parameters (a TransferFunction's "den").
struct CaseTable {
  std::vector<std::string> names;
  std::vector<std::vector<Json>> rows;  // rows[i][j]: case i, parameter names[j]
  std::size_t size() const { return rows.size(); }
};

using Axes = std::vector<std::pair<std::string, std::vector<Json>>>;

// Values of one swept parameter from text (surrounding whitespace ignored):
//   "12:22:101"      -> start:stop:count, numpy.linspace: value k = a + k*((b-a)/(n-1)) (the
//                       step computed first, as numpy does), the last exactly b; n a whole
//                       number in [1, kMaxCases], n == 1 -> [a]. a > b runs downward.
//   "[12, 14.5, 16]" -> a non-empty JSON list, one element per case (an array-valued case is
//                       written [[1,2,1],[1,3,3,1]]); null elements are refused.
//   "5", "2*Kp", "none", true -> one value, read as run's --set reads it (value_from_text):
//                       JSON if the text is JSON (5 stays an integer), else the text as a
//                       string (an expression for a numeric parameter, text for a text one).
// Any text with ':' outside a list is a range (a text value with ':' goes in a list: ["a:b"]).
std::vector<Json> parse_values(const std::string& text);

// Cartesian product: every combination, the first axis varying slowest (nested loops,
// itertools.product). No axes -> the empty table. Names must be non-empty and distinct, axes
// non-empty, and the product of sizes at most kMaxCases.
CaseTable grid(const Axes& axes);

// Zipped: case i takes the i-th value of every axis; all axes the same length, except that an
// axis of length 1 is broadcast to the others' length.
CaseTable zip(const Axes& axes);

// Every row of `a` with every row of `b` (a's rows slowest), columns a's then b's; names must
// not repeat. An empty table (no names, no rows) is the identity (returns the other).
CaseTable product(const CaseTable& a, const CaseTable& b);

struct Distribution {
  enum class Kind { Uniform, Normal, LogUniform, TruncatedNormal };
  Kind kind = Kind::Uniform;
  double a = 0, b = 1;    // uniform/loguniform: bounds a < b (loguniform a > 0); normal: mean, std
  double lo = 0, hi = 0;  // truncated normal: bounds lo < hi (a, b: the untruncated mean, std)
  // Inverse CDF at u in (0, 1) (else ParamError):
  //   uniform:     a + u (b - a)
  //   normal:      a + b normal_quantile(u)
  //   loguniform:  portable_exp(log a + u (log b - log a)), logs by portable_log
  //   truncnormal: alpha = (lo-a)/b, beta = (hi-a)/b; if alpha + beta <= 0 (range mostly below
  //                the mean): a + b Phi^-1(Phi(alpha) + u (Phi(beta) - Phi(alpha))); else the
  //                mirror image a - b Phi^-1(Phi(-alpha) - u (Phi(-alpha) - Phi(-beta))), so the
  //                probabilities are always taken from the accurate lower tail.
  // Bounded results are clamped to [a, b] / [lo, hi] against rounding.
  double quantile(double u) const;
  // "uniform(a, b)" etc. with %.17g numbers: parses back to the same distribution.
  std::string to_string() const;
};

// "uniform(2.6e-6, 3.9e-6)", "normal(1, 0.1)", "loguniform(1e-3, 1)",
// "truncnormal(mu, sigma, lo, hi)": whitespace allowed, arguments plain finite numbers. Refused:
// a >= b, sigma <= 0, loguniform bounds <= 0, and a truncation range holding so little of the
// normal's probability (< 1e-8 of the larger lower-tail CDF value) that its quantile would be
// mostly rounding.
Distribution parse_distribution(const std::string& text);

enum class Sampling { Random, LatinHypercube };

// n cases (1 <= n <= kMaxCases) from one Rng(seed); names non-empty and distinct; values JSON
// doubles. The draw order is part of the specification:
//   Random:         for case i = 0..n-1, for dimension j in order: x = dist_j.quantile(uniform()).
//   LatinHypercube: for dimension j in order: p = 0..n-1 shuffled by Fisher-Yates (for k = n-1
//                   down to 1: swap p[k] with p[next() % (k+1)]); then for i = 0..n-1:
//                   u = (p[i] + uniform()) / n, x = dist_j.quantile(u). When rounding makes u
//                   reach (p[i]+1)/n (possible for p[i] >= 1), u becomes the double just below
//                   it, so each stratum [k/n, (k+1)/n) holds exactly one u and u < 1.
CaseTable sample(const std::vector<std::pair<std::string, Distribution>>& dims, long n,
                 std::uint64_t seed, Sampling method = Sampling::Random);

// Cases from a CSV file: a header row of parameter names, then one row of numbers per case.
// Fields are comma-separated with optional surrounding whitespace; header names may be quoted
// ("Kp", no commas inside); lines whose first non-blank character is '#' and blank lines are
// skipped; CRLF accepted. Errors name file:line and what is wrong (column count, not a number,
// duplicate or empty name). Files over kMaxCsvBytes, more than kMaxCsvRows rows or
// kMaxCsvColumns columns are refused before they are parsed.
CaseTable read_case_csv(const std::string& path);
// The same from CSV text; `origin` names it in messages. read_case_csv calls it.
CaseTable parse_case_csv(const std::string& text, const std::string& origin);

}  // namespace blocksim

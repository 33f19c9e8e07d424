// Helpers shared by the standard blocks; internal to the block library. The helpers for blocks
// with modes (tie rule, mode refresh, zero-crossing names) are public:
// blocksim/blocks/switching.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/limits.hpp"

namespace blocksim::support {

// Port widths given as a vector parameter (Mux, Demux): whole numbers in [1, kMaxPortWidth],
// kMaxPortWidth in total.
inline std::vector<int> parse_widths(const std::vector<double>& widths) {
  if (widths.empty()) throw ParamError("widths", "must have at least one element");
  if (widths.size() > 1024) throw ParamError("widths", "at most 1024 ports");
  std::vector<int> out;
  double sum = 0;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    const double w = widths[i];
    if (!(w >= 1 && w <= kMaxPortWidth) || w != std::floor(w))
      throw ParamError("widths", "widths[" + std::to_string(i) +
                                     "] must be a whole number in [1, 1e+06], got " +
                                     format_number(w));
    out.push_back(static_cast<int>(w));
    sum += w;
  }
  if (sum > kMaxPortWidth)
    throw ParamError("widths", "the total width must be at most 1e+06, got " +
                                   std::to_string(static_cast<long long>(sum)));
  return out;
}

// Partials of a block with scalar ports only, as a small dense local Jacobian: row r is
// derivative r (r < nx) or output r - nx, column c is state c (c < nx) or input c - nx. The
// block fills J (zeros elsewhere) and scatter() writes the declared entries' values from it.
inline constexpr int kLocalMax = 8;
using LocalJacobian = double[kLocalMax][kLocalMax];
inline void scatter(const LocalJacobian& J, const std::vector<Partial>& pattern, int nx,
                    double* values) {
  for (std::size_t e = 0; e < pattern.size(); ++e) {
    const Partial& p = pattern[e];
    const int r = p.of_port < 0 ? p.of_index : nx + p.of_port;
    const int c = p.wrt_port < 0 ? p.wrt_index : nx + p.wrt_port;
    values[e] = J[r][c];
  }
}

}  // namespace blocksim::support

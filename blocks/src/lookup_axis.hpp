// LookupAxis: one axis of a lookup table (Lookup1D, Lookup2D); internal to the block library.
//
// An axis has breakpoints bp[0] < ... < bp[n-1] (n >= 2) and switching points s[0] < ... <
// s[K-1] where the interpolation changes formula: the breakpoints themselves for linear and
// cubic interpolation (kinks), the midpoints between breakpoints for nearest (jumps). The mode
// (a discrete state of the block) is the index of the interval u lies in,
//
//   mode m = the last index with s[m] <= u, -1 when u < s[0]   (m in [-1, K-1]),
//
// so a trial evaluation uses the formula of the current interval (smooth between events). Two
// zero crossings per axis, u - s[m] ("lower") and u - s[m+1] ("upper"), locate the next switching
// point on either side to solver tolerance; an exact zero follows the tie rule of support.hpp
// (on a switching point the current mode is kept). Past the last switching point on a side the
// crossing is a constant that never changes sign.
//
// weight() turns (u, mode) into a segment i in [0, n-2] and a weight w, the interpolant being
// (1 - w) v[i] + w v[i+1] on this axis, and dw/du:
//   linear:  w = (u - bp[i]) / (bp[i+1] - bp[i]); outside, clip holds w at 0 or 1 (dw/du = 0),
//            linear extrapolation continues the end segment's line;
//   nearest: w = 0 or 1 (the nearest breakpoint's value), dw/du = 0; ties at a midpoint go to
//            the upper breakpoint (u >= s[m] selects m + 1), as Simulink's Nearest does.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "blocksim/blocks/switching.hpp"
#include "blocksim/errors.hpp"
#include "support.hpp"

namespace blocksim::support {

// Throws ParamError(param) unless bp has at least `min_size` elements, all finite, strictly
// increasing; the message names the first bad index.
inline void check_breakpoints(const char* param, const std::vector<double>& bp,
                              std::size_t min_size = 2) {
  if (bp.size() < min_size)
    throw ParamError(param, "must have at least " + std::to_string(min_size) +
                                " breakpoints, got " + std::to_string(bp.size()));
  for (std::size_t i = 0; i < bp.size(); ++i) {
    if (!std::isfinite(bp[i]))
      throw ParamError(param, "must be finite, but " + std::string(param) + "[" +
                                  std::to_string(i) + "] = " + format_number(bp[i]));
    if (i > 0 && !(bp[i] > bp[i - 1]))
      throw ParamError(param, "must be strictly increasing, but " + std::string(param) + "[" +
                                  std::to_string(i) + "] = " + format_number(bp[i]) + " follows " +
                                  std::string(param) + "[" + std::to_string(i - 1) +
                                  "] = " + format_number(bp[i - 1]));
  }
}

class LookupAxis {
 public:
  enum class Kind { Linear, Nearest };
  struct Weight {
    int i;         // segment: interpolate between bp[i] and bp[i+1]
    double w, dw;  // weight of bp[i+1] and its derivative with respect to u
  };

  // bp checked by check_breakpoints().
  LookupAxis(std::vector<double> bp, Kind kind, bool extrapolate)
      : bp_(std::move(bp)), nearest_(kind == Kind::Nearest), extrapolate_(extrapolate) {
    if (nearest_) {
      for (std::size_t i = 0; i + 1 < bp_.size(); ++i) s_.push_back(0.5 * (bp_[i] + bp_[i + 1]));
    } else {
      s_ = bp_;
    }
  }

  const std::vector<double>& breakpoints() const { return bp_; }
  int num_breakpoints() const { return static_cast<int>(bp_.size()); }

  // The mode for u, keeping the current mode m on a tie (u exactly on one of its ends).
  int mode_for(double u, int m) const {
    if (agrees(m, u)) return m;
    return static_cast<int>(std::upper_bound(s_.begin(), s_.end(), u) - s_.begin()) - 1;
  }
  // True when u lies in mode m's closed interval (the mode needs no refresh).
  bool agrees(int m, double u) const {
    const int k = static_cast<int>(s_.size());
    if (m < -1 || m >= k) return false;
    return (m < 0 || u >= s_[m]) && (m + 1 >= k || u <= s_[m + 1]);
  }
  // g[0] = u - s[m] (lower), g[1] = u - s[m+1] (upper); constants past the end switching points.
  void crossings(double u, int m, double* g) const {
    const int k = static_cast<int>(s_.size());
    g[0] = m >= 0 ? switching::tie(u - s_[m], 1.0) : 1.0;
    g[1] = m + 1 < k ? switching::tie(u - s_[m + 1], -1.0) : -1.0;
  }
  // The segment and weight of u in mode m (see the header comment).
  Weight weight(double u, int m) const {
    const int n = num_breakpoints();
    if (nearest_) {  // mode m selects breakpoint m + 1
      const int node = m + 1;
      return node < n - 1 ? Weight{node, 0.0, 0.0} : Weight{n - 2, 1.0, 0.0};
    }
    const int i = std::clamp(m, 0, n - 2);
    const double h = bp_[i + 1] - bp_[i];
    if (!extrapolate_ && m < 0) return {0, 0.0, 0.0};
    if (!extrapolate_ && m > n - 2) return {n - 2, 1.0, 0.0};
    return {i, (u - bp_[i]) / h, 1.0 / h};
  }

 private:
  std::vector<double> bp_, s_;
  bool nearest_, extrapolate_;
};

}  // namespace blocksim::support

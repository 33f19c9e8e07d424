// Helpers shared by the standard blocks; internal to the block library. Mostly for the blocks
// with modes (Saturation, DeadZone, Abs, Sign, Integrator).
//
// Zero crossings with a tie rule. A block's zero-crossing function is the plain distance to its
// switching point (u - upper, x - lower, ...), so that the direction the engine reports reads
// naturally ("upper (rising)": u went above upper). Only an exact 0 is special: it is returned
// as a tiny value (kTie) on the side of the current mode (`toward`). CVODE deactivates a root
// function that is exactly zero at a restart and then misses the crossing that follows (e.g. a
// Saturation of sin(t) with upper = 0 started at t = 0); with the tie rule a root is reported as
// soon as the signal is strictly past the switching point, and the handler can derive the new mode
// from the signal alone.
//
// Mode refresh. Zero crossings only see continuous motion. When an input jumps at another block's
// event (a Step, a Pulse edge, a sample hit, a reset), the mode may disagree with the input after
// the event. Such blocks report a time event from next_time_event() while their mode disagrees
// with their inputs and re-derive the mode in on_time_event(); the engine runs it in the same
// instant. (The engine also fires the crossings that a jump makes; the refresh keeps modes right
// where a jump lands exactly on a switching point.)
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/errors.hpp"

namespace blocksim::support {

// The magnitude that stands for an exact zero: 2^-511, the smallest power of two whose product
// with itself is still a normal double. CVODE tests a sign change as g_lo * g_hi < 0, which a
// smaller value (e.g. DBL_MIN) times a small g_hi underflows to -0, losing the crossing.
inline constexpr double kTie = 0x1p-511;

// d, or (for an exact zero) kTie on the side `toward` (+1 or -1).
inline double tie(double d, double toward) {
  if (d > 0.0 || d < 0.0) return d;
  return toward > 0.0 ? kTie : -kTie;
}

// The time at which a block whose mode disagrees with its inputs asks to be refreshed: now. The
// engine runs time events that fall due at an instant after that instant's other events (also
// after zero crossings), before it logs the instant.
inline double refresh_time(double t) { return t; }

// Three-way mode of a signal against [lo, hi]: +1 above, -1 below, 0 inside. On a boundary
// (a tie) the current mode `m` is kept if it is one of the two adjacent modes.
inline int three_way(double u, double lo, double hi, int m) {
  if (u > hi) return 1;
  if (u < lo) return -1;
  if (u == hi && m > 0) return 1;
  if (u == lo && m < 0) return -1;
  return 0;
}

// True when mode `m` is a valid branch for u against [lo, hi] (boundaries accept both sides).
inline bool agrees(int m, double u, double lo, double hi) {
  if (m > 0) return u >= hi;
  if (m < 0) return u <= lo;
  return u >= lo && u <= hi;
}

// "name" for width 1, "name[k]" otherwise: zero-crossing names in event records.
inline std::string element_name(const char* name, int k, int width) {
  return width == 1 ? std::string(name) : std::string(name) + "[" + std::to_string(k) + "]";
}

// Port widths given as a vector parameter (Mux, Demux): whole numbers in [1, kMaxWidth].
inline constexpr double kMaxWidth = 1e6;
inline std::vector<int> parse_widths(const std::vector<double>& widths) {
  if (widths.empty()) throw ParamError("widths", "must have at least one element");
  if (widths.size() > 1024) throw ParamError("widths", "at most 1024 ports");
  std::vector<int> out;
  double sum = 0;
  for (std::size_t i = 0; i < widths.size(); ++i) {
    const double w = widths[i];
    if (!(w >= 1 && w <= kMaxWidth) || w != std::floor(w))
      throw ParamError("widths", "widths[" + std::to_string(i) +
                                     "] must be a whole number in [1, 1e+06], got " +
                                     format_number(w));
    out.push_back(static_cast<int>(w));
    sum += w;
  }
  if (sum > kMaxWidth)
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

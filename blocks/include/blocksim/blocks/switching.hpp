// Helpers for blocks with modes (switching blocks): the built-in ones (Saturation, DeadZone, Abs,
// Sign, Integrator, Switch, Relay, ...) use them, and so can a plugin's block.
//
// A switching block keeps a mode per element in a discrete state. The mode selects the branch,
// so the right-hand side stays smooth between events: a trial state past a switching point still
// sees the branch of the current mode. A zero crossing per switching point locates the switch to
// solver tolerance, and its handler picks the new mode from the signal.
//
// Zero crossings with a tie rule. A block's zero-crossing function is the plain distance to its
// switching point (u - upper, x - lower, ...), so that the direction the engine reports reads
// naturally ("upper (rising)": u went above upper). Only an exact 0 is special: tie() returns it
// as a tiny value (kTie) on the side of the current mode (`toward`). CVODE deactivates a root
// function that is exactly zero at a restart and then misses the crossing that follows (e.g. a
// Saturation of sin(t) with upper = 0 started at t = 0); with the tie rule a root is reported as
// soon as the signal is strictly past the switching point, and the handler can derive the new mode
// from the signal alone.
//
// Mode refresh. Zero crossings only see continuous motion. When an input jumps at another block's
// event (a Step, a Pulse edge, a sample hit, a reset), the mode may disagree with the input after
// the event. Such blocks report a time event from next_time_event() while their mode disagrees
// with their inputs (refresh_when) and re-derive the mode in on_time_event(); the engine runs it
// in the same instant. (The engine also fires the crossings that a jump makes; the refresh keeps
// modes right where a jump lands exactly on a switching point.)
#pragma once

#include <string>

#include "blocksim/block.hpp"

namespace blocksim::switching {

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

// next_time_event() of a switching block: now while some mode is stale, otherwise never.
inline double refresh_when(bool stale, double t) { return stale ? refresh_time(t) : kInfinity; }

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

// How a mode treats a signal exactly on a switching point:
//   Ties::Keep   the current mode stays if it is one of the two adjacent modes (hysteresis-free
//                holding: Saturation, DeadZone, Abs);
//   Ties::Middle u = lo = hi is a mode of its own, mode 0 (Sign, Switch). A zero crossing then
//                watches only the side the mode is on: u - hi while the mode is <= 0, u - lo while
//                it is >= 0, so that leaving 0 either way, or passing through it, fires one.
enum class Ties { Keep, Middle };

// The switching points of one signal element and its three-way mode (-1 below lo, 0 between,
// +1 above hi), with a zero crossing for each watched point (hi first, then lo). An element's
// mode picking, refresh test and zero-crossing functions, shared by the blocks that switch on
// [lo, hi] (PiecewiseBlock, Switch, ...).
struct Points {
  double lo, hi;  // lo <= hi
  Ties ties = Ties::Keep;
  bool watch_lo = true, watch_hi = true;  // false: no zero crossing (an infinite point)

  int crossings() const { return (watch_hi ? 1 : 0) + (watch_lo ? 1 : 0); }
  // The mode for u given the current mode m (kept on a tie under Ties::Keep).
  int mode_for(double u, int m) const { return three_way(u, lo, hi, ties == Ties::Keep ? m : 0); }
  // False when mode m must be refreshed for u (after a jump at another block's event).
  bool agrees(int m, double u) const {
    return ties == Ties::Keep ? switching::agrees(m, u, lo, hi) : m == mode_for(u, m);
  }
  // The crossings() zero-crossing values of u in mode m, into g; returns g past them. Under
  // Ties::Middle an unwatched side is a constant of the current side: it never crosses.
  double* zero_crossings(double u, double m, double* g) const {
    const bool middle = ties == Ties::Middle;
    if (watch_hi) *g++ = middle && m > 0 ? 1.0 : tie(u - hi, m > 0 ? 1.0 : -1.0);
    if (watch_lo) *g++ = middle && m < 0 ? -1.0 : tie(u - lo, m < 0 ? -1.0 : 1.0);
    return g;
  }
};

// "name" for width 1, "name[k]" otherwise: zero-crossing names in event records.
inline std::string element_name(const char* name, int k, int width) {
  return width == 1 ? std::string(name) : std::string(name) + "[" + std::to_string(k) + "]";
}

}  // namespace blocksim::switching

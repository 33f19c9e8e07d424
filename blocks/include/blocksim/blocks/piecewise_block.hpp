// PiecewiseBlock: the base of the blocks whose output is a piecewise function of their input,
// element-wise, with a mode per element (Saturation, DeadZone, Abs, Sign).
//
//   mode -1: u below lo,   mode 0: u between lo and hi,   mode +1: u above hi.
//
// The mode (a discrete state) selects the branch, so the right-hand side stays smooth between
// events: a trial state past a switching point still sees the branch of the current mode. Each
// finite, named switching point has a zero crossing per element, u - hi first, then u - lo
// ("hi (rising)": u went above hi), which locates it to solver tolerance and switches the mode.
// The initial mode is set from the input in initialize(); when u jumps at another block's event, a
// mode refresh (a time event at that instant) corrects it. See blocks/src/support.hpp for the tie
// rule and the refresh.
//
// Ties (u exactly on a switching point) follow one of two rules:
//   Ties::Keep   the current mode stays if it is one of the two adjacent modes (hysteresis-free
//                holding: Saturation, DeadZone, Abs);
//   Ties::Middle u = lo = hi is a mode of its own, mode 0 (Sign). A zero crossing then watches
//                only the side the mode is on: u - hi while the mode is <= 0, u - lo while it is
//                >= 0, so that leaving 0 either way, or passing through it, fires one crossing.
//
// A derived block says what is particular to it: its switching points (in the constructor) and
// its branch formulas (calc_output, reading the modes from ctx.xd()).
#pragma once

#include "blocksim/block.hpp"

namespace blocksim {

class PiecewiseBlock : public Block {
 public:
  enum class Ties { Keep, Middle };
  struct Switching {
    double lo, hi;        // lo <= hi; an infinite one has no zero crossing
    const char* lo_name;  // zero-crossing name; nullptr: no zero crossing for lo
    const char* hi_name;  // the same for hi
    Ties ties = Ties::Keep;
    double initial_mode = 0.0;  // the mode kept on a tie in initialize()
  };

  void calc_zero_crossings(const Context& ctx, double* g) const final;
  void on_zero_crossing(int index, bool rising, EventContext& ctx) const final;
  void initialize(EventContext& ctx) const final;
  double next_time_event(const Context& ctx) const final;
  void on_time_event(EventContext& ctx) const final;

 protected:
  // Checks width (>= 1), then adds input u, output y, one mode per element and the zero crossings.
  PiecewiseBlock(int width, const Switching& s);

  int width_;
  double lo_, hi_;

 private:
  int mode_for(double u, int m) const;
  bool agrees(int m, double u) const;

  bool watch_lo_, watch_hi_;
  Ties ties_;
  double initial_mode_;
  int per_;  // zero crossings per element: hi first, then lo
};

}  // namespace blocksim

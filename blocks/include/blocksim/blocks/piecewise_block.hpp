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
// mode refresh (a time event at that instant) corrects it. See blocksim/blocks/switching.hpp for
// the tie rule and the refresh.
//
// Ties (u exactly on a switching point) follow switching::Ties: Keep (Saturation, DeadZone, Abs)
// or Middle (Sign: u = lo = hi is mode 0 of its own).
//
// A derived block says what is particular to it: its switching points (in the constructor) and
// its branch formulas (calc_output, reading the modes from ctx.xd()).
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/blocks/switching.hpp"

namespace blocksim {

class PiecewiseBlock : public Block {
 public:
  using Ties = switching::Ties;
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
  switching::Points points_;  // of every element
  double initial_mode_;
  int per_;  // zero crossings per element: hi first, then lo
};

}  // namespace blocksim

// ModeBlock: the base of switching blocks whose discrete states are modes that follow from the
// inputs (and, with hysteresis or a tie rule, from the modes before them). The modes are set by
// update_modes() at the start (keep = false: there are none before), at each of the block's zero
// crossings and at a mode refresh (keep = true): a time event at the current instant, asked for
// when modes_stale() finds an input carried past a boundary by a jump at another block's event
// (switching::refresh_when), where no crossing fires. A derived block declares its modes and
// zero crossings, and gives these two functions.
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/blocks/switching.hpp"

namespace blocksim {

class ModeBlock : public Block {
 public:
  void initialize(EventContext& ctx) const final { update_modes(ctx, false); }
  void on_zero_crossing(int, bool, EventContext& ctx) const final { update_modes(ctx, true); }
  void on_time_event(EventContext& ctx) const final { update_modes(ctx, true); }
  double next_time_event(const Context& ctx) const final {
    return switching::refresh_when(modes_stale(ctx), ctx.time());
  }

 protected:
  // Sets the modes from the inputs; keep: where the block's tie rule says so, a mode stays.
  virtual void update_modes(EventContext& ctx, bool keep) const = 0;
  // True when some mode disagrees with the inputs.
  virtual bool modes_stale(const Context& ctx) const = 0;
};

}  // namespace blocksim

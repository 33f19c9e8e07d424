// SignModeBlock: the base of the blocks whose mode per element is the sign of a difference
//
//   d = u_a - u_b   (or d = u_a - offset, without a second port),   mode = -1, 0 or +1,
//
// (Switch: d = u2 - threshold; RelationalOperator: d = u1 - u2). d = 0 is a mode of its own
// (switching::Ties::Middle), so an input sitting exactly on the switching point gets its own
// branch and leaving it either way fires a crossing. Two zero crossings per element, g = d:
// `up` (watched while the mode is <= 0; "<up> (rising)": d went above 0) and `down` (watched
// while the mode is >= 0). The mode is set from d at the start, at each crossing, and by a mode
// refresh when d jumps at another block's event (ModeBlock); see blocksim/blocks/switching.hpp. A
// derived block adds its ports and its branch formulas.
#pragma once

#include "blocksim/blocks/mode_block.hpp"
#include "blocksim/blocks/switching.hpp"

namespace blocksim {

class SignModeBlock : public ModeBlock {
 public:
  void calc_zero_crossings(const Context& ctx, double* g) const final;

 protected:
  struct Difference {
    int plus_port;   // u_a
    int minus_port;  // u_b; -1: none, d = u_a - offset
    double offset;
  };
  // Checks width (>= 1), adds one mode per element and the zero crossings; the derived block
  // adds the ports.
  SignModeBlock(int width, const Difference& d, const char* up, const char* down);

  int width_;

 private:
  double difference(const Context& ctx, int k) const;
  void update_modes(EventContext& ctx, bool keep) const final;
  bool modes_stale(const Context& ctx) const final;

  Difference d_;
  switching::Points points_;  // lo = hi = 0, Ties::Middle
};

}  // namespace blocksim

// Relay: an on/off switch with hysteresis, element-wise.
//
//   on  when u >= on_point,  off when u <= off_point,  unchanged in between;
//   y = on_value while on, off_value while off.
//
// With on_point = off_point the relay is on for u >= on_point and off below (on takes the tie).
// The state (a discrete state per element, 1 on, 0 off) selects the output, so y switches exactly
// at the located crossing, never at a trial state. Two zero crossings per element: "on" (g = u -
// on_point, watched while off: "on (rising)" switches it on) and "off" (g = u - off_point, watched
// while on: "off (falling)" switches it off); the unwatched one is a constant of its side, so it
// never fires. The state at the start is initial_on, then the rule above applied to u(t_start)
// (so initial_on only matters for off_point < u < on_point); a jump of u at another block's
// event is corrected by a mode refresh.
//
// Partials: none (y is a function of the state; dy/du = 0 between switches): an empty pattern.
//
// | ports   | inputs: u (width); outputs: y (width)                                            |
// | params  | on_point = 0, off_point = 0 (<= on_point); on_value = 1, off_value = 0;          |
// |         | initial_on = false; width = 1                                                     |
// | states  | discrete: per element 1 (on) or 0 (off)                                           |
#pragma once

#include "blocksim/blocks/mode_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Relay : public ModeBlock {
 public:
  static constexpr const char* kType = "Relay";
  static constexpr const char* kDoc =
      "Relay with hysteresis: on_value after u reaches on_point, off_value after u falls to "
      "off_point.";
  struct Params {
    double on_point = 0.0;
    double off_point = 0.0;
    double on_value = 1.0;
    double off_value = 0.0;
    bool initial_on = false;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Relay(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;

 private:
  double state_for(double u, double on) const;
  void update_modes(EventContext& ctx, bool keep) const override;
  bool modes_stale(const Context& ctx) const override;

  Params p_;
};

}  // namespace blocksim

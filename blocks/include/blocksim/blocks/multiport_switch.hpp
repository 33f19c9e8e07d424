// MultiportSwitch: y = u_p, the data input selected by the control, p = round(control) (1-based,
// halves away from zero, clamped to 1..n).
//
// Mode (a discrete state): the selected port p, so y takes the branch of the mode between events
// and switches exactly at the located crossing. Two zero crossings on the control c: "up" (g = c
// - (p + 1/2); "up (rising)": c went above it, not watched at p = n) and "down" (g = c - (p -
// 1/2), not watched at p = 1); the handler selects again. Tie rule: on a boundary c = p +- 1/2
// the current port is kept (the crossing fires once c is strictly past); at the start, and at a
// mode refresh after a jump of c at another block's event, p = round(c) clamped. A control
// outside [1, n] selects the first or the last port (Simulink reports an error or uses the last
// port there).
//
// Partials (by the mode): dy/du_p = 1, 0 for the other data inputs; y does not depend on the
// control between switches.
//
// | ports   | inputs: control (1), u1..un (width each); outputs: y (width)         |
// | params  | inputs = 2 (data inputs, 1..64); width = 1                            |
// | states  | discrete: the selected port p (1..n)                                  |
#pragma once

#include "blocksim/blocks/mode_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class MultiportSwitch : public ModeBlock {
 public:
  static constexpr const char* kType = "MultiportSwitch";
  static constexpr const char* kDoc =
      "Multiport switch: y = u_p, p = round(control) (1-based, clamped to 1..inputs).";
  struct Params {
    int inputs = 2;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit MultiportSwitch(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;

 private:
  // The port for control c, keeping `current` (0: none) while c is on or between its boundaries.
  double port_for(double c, double current) const;
  void update_modes(EventContext& ctx, bool keep) const override;
  bool modes_stale(const Context& ctx) const override;

  int inputs_, width_;
};

}  // namespace blocksim

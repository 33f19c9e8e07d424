// Switch: y = u1 where the control u2 passes the criterion, else u3, element-wise.
//
//   criterion "u2>=threshold": y = u1 if u2 >= threshold, else u3
//   criterion "u2>threshold":  y = u1 if u2 >  threshold, else u3
//   criterion "u2~=0":         y = u1 if u2 != 0,         else u3 (threshold unused)
//
// Mode per element (a discrete state): the sign of d = u2 - threshold (d = u2 for "u2~=0"),
// -1, 0 or +1; the criterion passes in modes >= 0, > 0 or != 0. The output takes the branch of the
// mode, so the right-hand side stays smooth between events and y switches exactly at the located
// crossing of u2 through the threshold, never at a trial state. d = 0 is a mode of its own (as in
// Sign), so that u2 sitting on the threshold (a Constant, a Step to it) gives the criterion's
// value there and leaving it either way fires a crossing. Two zero crossings per element:
// "above" (g = d, watched while the mode is <= 0; "above (rising)": u2 went above the threshold)
// and "below" (watched while the mode is >= 0). The modes, crossings, initial mode and refresh
// after a jump of u2 are SignModeBlock's; see blocksim/blocks/sign_mode_block.hpp.
//
// Partials (by the mode): dy/du1 = 1 where the criterion passes, else dy/du3 = 1; y does not
// depend on u2 between switches.
//
// | ports   | inputs: u1, u2 (control), u3 (width each); outputs: y (width)                 |
// | params  | criterion = "u2>=threshold" ("u2>threshold", "u2~=0"); threshold = 0; width = 1 |
// | states  | discrete: mode per element (-1/0/+1: the sign of u2 - threshold)              |
#pragma once

#include "blocksim/blocks/sign_mode_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Switch : public SignModeBlock {
 public:
  static constexpr const char* kType = "Switch";
  static constexpr const char* kDoc =
      "Switch: y = u1 where the control u2 passes the criterion (u2 >= threshold, u2 > "
      "threshold or u2 ~= 0), else u3.";
  enum class Criterion { AtLeast, Above, NonZero };
  struct Params {
    Criterion criterion = Criterion::AtLeast;
    double threshold = 0.0;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Switch(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  bool passes(double mode) const;

  Criterion criterion_;
};

}  // namespace blocksim

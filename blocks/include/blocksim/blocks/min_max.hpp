// MinMax: the smallest or largest of the candidates.
//
//   inputs = 1:  y = min or max over the elements of u (width w), a scalar;
//   inputs = n:  y[k] = min or max over u1[k]..un[k], element-wise (width w).
//
// Mode per output element (a discrete state): the index j of the selected candidate, so y = the
// selected candidate's value between events and the right-hand side stays smooth. One zero
// crossing per output element and candidate: g = u_sel - u_j for max (u_j - u_sel for min),
// which falls below 0 when candidate j overtakes the selected one ("u2 (falling)": u2 became the
// largest; for inputs = 1 the name is the element, "u[j]"); it is the constant 1 for the
// selected candidate itself. The handler selects the best candidate again. Tie rule: on a tie
// the selected candidate stays (the crossing fires once j is strictly better; y is the same
// value either way); at the start the lowest index wins among equal candidates. A jump of the
// inputs at another block's event that makes another candidate strictly better is corrected by a
// mode refresh (a time event at that instant).
//
// Partials (by the mode): dy/du_sel = 1, 0 for the other candidates.
//
// | ports   | inputs: u (inputs = 1) or u1..un (width each); outputs: y (1 or width)       |
// | params  | function = "min" ("max"); inputs = 1 (1..64); width = 1                        |
// | states  | discrete: the selected candidate's index per output element (0-based)          |
#pragma once

#include <string>

#include "blocksim/blocks/mode_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class MinMax : public ModeBlock {
 public:
  static constexpr const char* kType = "MinMax";
  static constexpr const char* kDoc =
      "Min or max over the inputs element-wise, or over the elements of one input.";
  struct Params {
    std::string function = "min";
    int inputs = 1;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit MinMax(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;

 private:
  // sign_ * candidate j of output element k: the largest score is selected.
  double score(const Context& ctx, int k, int j) const;
  // The best candidate of output element k, keeping `current` on a tie.
  int select(const Context& ctx, int k, int current) const;
  void update_modes(EventContext& ctx, bool keep) const override;
  bool modes_stale(const Context& ctx) const override;

  double sign_;     // +1 max, -1 min
  bool one_input_;  // candidates are the elements of u
  int outputs_, candidates_;
};

}  // namespace blocksim

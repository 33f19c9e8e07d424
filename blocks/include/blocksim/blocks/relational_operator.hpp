// RelationalOperator: y = 1 where u1 <op> u2 holds, else 0, element-wise, for op one of
// ==, ~=, <, <=, >, >=.
//
// Mode per element (a discrete state): the sign of d = u1 - u2, -1, 0 or +1; the output is the
// operator applied to the mode (e.g. "<=": mode <= 0), so it switches exactly at the located
// crossing of u1 and u2, never at a trial state. Tie rule: u1 = u2 exactly is mode 0 of its own,
// so ==, <= and >= hold while the inputs are exactly equal (constants, held values, a jump onto
// each other); two continuous signals that cross are equal only at one instant, and the crossing
// handler already sees d strictly past 0, so "==" stays 0 for them (as in a fixed-step Simulink
// run, which almost never samples the instant). Two zero crossings per element, g = d: "above"
// (watched while the mode is <= 0; "above (rising)": u1 went above u2) and "below" (watched while
// the mode is >= 0). The modes, crossings and the refresh after a jump are SignModeBlock's; see
// blocksim/blocks/sign_mode_block.hpp.
//
// Partials: none (y is a function of the mode; dy/du = 0 between switches): an empty pattern.
//
// | ports   | inputs: u1, u2 (width each); outputs: y (width), 1 or 0            |
// | params  | operator = "==" ("~=", "<", "<=", ">", ">="); width = 1             |
// | states  | discrete: mode per element (-1/0/+1: the sign of u1 - u2)           |
#pragma once

#include "blocksim/blocks/sign_mode_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class RelationalOperator : public SignModeBlock {
 public:
  static constexpr const char* kType = "RelationalOperator";
  static constexpr const char* kDoc =
      "Relational operator: y = 1 where u1 <op> u2 (==, ~=, <, <=, >, >=), else 0.";
  enum class Op { Equal, NotEqual, Less, LessEqual, Greater, GreaterEqual };
  struct Params {
    Op op = Op::Equal;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit RelationalOperator(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;

 private:
  bool holds(double mode) const;

  Op op_;
};

}  // namespace blocksim

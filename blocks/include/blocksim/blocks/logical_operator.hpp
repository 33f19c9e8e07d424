// LogicalOperator: y = 1 or 0, the logical operator over the inputs u1..un, element-wise; an
// input element is true when it is != 0.
//
//   AND: all true   OR: any true   NAND: not all true   NOR: none true
//   XOR: an odd number true   NOT: u1 false (one input only)
//
// No modes and no zero crossings: the inputs are meant to be logic signals (a
// RelationalOperator's, a Relay's, a Pulse), piecewise constant with their switches at events,
// where the output follows at the same instant. A continuous input passing through 0 changes the
// truth only at that instant (a set of measure zero); one that sits exactly at 0 and then leaves
// it would make an unlocated jump: compare it first (RelationalOperator, Sign).
//
// Partials: none (dy/du = 0 wherever y is continuous): an empty pattern.
//
// | ports   | inputs: u1..un (width); outputs: y (width), 1 or 0                        |
// | params  | operator = "AND" ("OR", "NAND", "NOR", "XOR", "NOT"); inputs = 2 (1 for NOT, |
// |         | 1..64); width = 1                                                          |
// | states  | none                                                                        |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class LogicalOperator : public Block {
 public:
  static constexpr const char* kType = "LogicalOperator";
  static constexpr const char* kDoc =
      "Logical operator (AND, OR, NAND, NOR, XOR, NOT) over the inputs, true where != 0: y = 1 "
      "or 0.";
  enum class Op { And, Or, Nand, Nor, Xor, Not };
  struct Params {
    Op op = Op::And;
    int inputs = 2;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit LogicalOperator(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;

 private:
  Op op_;
  int inputs_, width_;
};

}  // namespace blocksim

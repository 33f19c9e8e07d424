// Fcn: y = f(t, u1, ..., uN), an expression evaluated at run time with muParser.
//
// expr is written in muParser's syntax (+ - * / ^, comparisons, ?:, sin cos tan asin acos atan
// sinh cosh tanh exp log ln log2 log10 sqrt abs sign rint min max sum avg, constants pi and
// e). The variables are t (the time) and the inputs: u for a single input (u1 is the same
// value), u1..uN for inputs = N > 1. Every input is scalar.
//
// The expression is parsed once in the constructor (a syntax error or an unknown variable is a
// ParamError with muParser's message and position). muParser binds variables by address, and
// calc_output is const and shared by concurrent runs, so each run gets its own parser in its
// Work (make_work), compiled once and bound to that Work's own value buffer; calc_output writes
// t and u into the buffer and evaluates the compiled bytecode (no allocation, no parsing). The
// Work holds no state between calls (it saves as an empty list).
//
// Partials: not given: the engine differentiates the block numerically (along its colouring
// directions). Output y feeds through from every input.
//
// | ports   | inputs: u (inputs = 1) or u1..uN; outputs: y                                 |
// | params  | expr (required); inputs = 1 (1..64)                                            |
// | states  | none                                                                           |
#pragma once

#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Fcn : public Block {
 public:
  static constexpr const char* kType = "Fcn";
  static constexpr const char* kDoc =
      "Expression block: y = f(t, u1, ..., uN), muParser syntax, parsed once.";
  struct Params {
    std::string expr;
    int inputs = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Fcn(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  std::unique_ptr<Work> make_work() const override;

 private:
  std::string expr_;
  std::vector<std::string> names_;  // variable k + 1 (after t) is input k; "u1" aliases "u"
  int inputs_;
};

}  // namespace blocksim

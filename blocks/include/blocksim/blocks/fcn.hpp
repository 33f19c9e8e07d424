// Fcn: y = f(t, u1, ..., uN), an expression evaluated at run time, whose discontinuities are
// located by zero crossings.
//
// expr is written in muParser's syntax (+ - * / ^, comparisons, && || !, c ? a : b, sin cos
// tan asin acos atan atan2 sinh cosh tanh asinh acosh atanh exp log ln log2 log10 sqrt, min
// max sum avg, abs sign rint floor ceil round fix mod rem, constants pi and e). The variables
// are t (the time) and the inputs: u for a single input (u1 is the same value), u1..uN for
// inputs = N > 1. Every input is scalar.
//
// Discontinuities (beyond Simulink, whose Fcn has none). Each discontinuous operator is a
// switch with a mode (a discrete state) and two zero crossings, as in the built-in switching
// blocks: a comparison c = a < b reads the sign mode of d = a - b, abs(x) is x or -x by the
// sign mode of x, floor(x) is its integer mode n, valid for n <= x < n + 1, and so on
// (FcnProgram in src/fcn_program.hpp lists them all). Between events the modes are held, so
// the right-hand side stays smooth and the solver cannot step over a switch; the solver
// locates d = 0 (or x = n, x = n + 1) to its tolerance, and there the modes are set again from
// the values. x' = (sin(t) > 0 ? 1 : -1) integrates to x(10) = 2.56637... at the default
// settings. zero_crossings = false evaluates every operator exactly instead (no modes, no
// events: the solver may step over a switch, as in Simulink's Fcn).
//
// The expression is compiled once, in the constructor (a syntax error or an unknown name is a
// ParamError with its position), into a stack program evaluated without allocation; each run
// lends its own stack (Work). Partials: not given: the engine differentiates the block
// numerically, with the modes held. Output y feeds through from every input.
//
// | ports   | inputs: u (inputs = 1) or u1..uN; outputs: y                                 |
// | params  | expr (required); inputs = 1 (1..64); zero_crossings = true                     |
// | states  | discrete: one mode per switch (none without discontinuous operators)           |
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "blocksim/blocks/mode_block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

namespace fcn {
class Program;
}

class Fcn : public ModeBlock {
 public:
  static constexpr const char* kType = "Fcn";
  static constexpr const char* kDoc =
      "Expression block: y = f(t, u1, ..., uN), muParser syntax; its discontinuities (comparisons, "
      "abs, floor, min, ...) are located by zero crossings.";
  struct Params {
    std::string expr;
    int inputs = 1;
    bool zero_crossings = true;
  };
  static const ParamTable<Params>& param_table();
  explicit Fcn(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_zero_crossings(const Context& ctx, double* g) const override;
  std::unique_ptr<Work> make_work() const override;

 private:
  void update_modes(EventContext& ctx, bool keep) const override;
  bool modes_stale(const Context& ctx) const override;
  // t and the inputs into the run's buffer; returns it.
  double* load(const Context& ctx) const;

  std::shared_ptr<const fcn::Program> program_;
  int inputs_;
  bool modes_;  // false: evaluated exactly (zero_crossings = false, or nothing discontinuous)
};

}  // namespace blocksim

#include "blocksim/blocks/relational_operator.hpp"

namespace blocksim {

const ParamTable<RelationalOperator::Params>& RelationalOperator::param_table() {
  static const auto t = ParamTable<Params>()
                            .choice("operator", &Params::op, "the relation of u1 to u2",
                                    {{"==", Op::Equal},
                                     {"~=", Op::NotEqual},
                                     {"<", Op::Less},
                                     {"<=", Op::LessEqual},
                                     {">", Op::Greater},
                                     {">=", Op::GreaterEqual}})
                            .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

// d = u1 - u2 ("above": u1 went above u2).
RelationalOperator::RelationalOperator(const Params& p)
    : SignModeBlock(p.width, {0, 1, 0.0}, "above", "below"), op_(p.op) {
  add_input("u1", width_);
  add_input("u2", width_);
  add_output("y", width_);
  provide_partials();  // y is a function of the mode alone
}

bool RelationalOperator::holds(double mode) const {
  switch (op_) {
    case Op::Equal:
      return mode == 0.0;
    case Op::NotEqual:
      return mode != 0.0;
    case Op::Less:
      return mode < 0.0;
    case Op::LessEqual:
      return mode <= 0.0;
    case Op::Greater:
      return mode > 0.0;
    case Op::GreaterEqual:
      return mode >= 0.0;
  }
  return false;
}

void RelationalOperator::calc_output(const Context& ctx, int, double* y) const {
  const double* m = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = holds(m[k]) ? 1.0 : 0.0;
}

}  // namespace blocksim

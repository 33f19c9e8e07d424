#include "blocksim/blocks/logical_operator.hpp"

#include <string>

#include "blocksim/errors.hpp"

namespace blocksim {

const ParamTable<LogicalOperator::Params>& LogicalOperator::param_table() {
  static const auto t = ParamTable<Params>()
                            .choice("operator", &Params::op, "the logical operator",
                                    {{"AND", Op::And},
                                     {"OR", Op::Or},
                                     {"NAND", Op::Nand},
                                     {"NOR", Op::Nor},
                                     {"XOR", Op::Xor},
                                     {"NOT", Op::Not}})
                            .integer("inputs", &Params::inputs, "", "number of inputs (1 for NOT)",
                                     check::range(1, 64))
                            .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

LogicalOperator::LogicalOperator(const Params& p) : op_(p.op), inputs_(p.inputs), width_(p.width) {
  if (op_ == Op::Not && inputs_ != 1)
    throw ParamError("inputs", "must be 1 for NOT, got " + std::to_string(inputs_));
  declare_no_time_events();
  for (int i = 0; i < inputs_; ++i) add_input("u" + std::to_string(i + 1), width_);
  add_output("y", width_);
  provide_partials();  // y is piecewise constant in the inputs
}

void LogicalOperator::calc_output(const Context& ctx, int, double* y) const {
  for (int k = 0; k < width_; ++k) {
    int true_count = 0;
    for (int i = 0; i < inputs_; ++i) true_count += ctx.input(i)[k] != 0.0 ? 1 : 0;
    bool out = false;
    switch (op_) {
      case Op::And:
        out = true_count == inputs_;
        break;
      case Op::Or:
        out = true_count > 0;
        break;
      case Op::Nand:
        out = true_count < inputs_;
        break;
      case Op::Nor:
        out = true_count == 0;
        break;
      case Op::Xor:
        out = true_count % 2 == 1;
        break;
      case Op::Not:
        out = true_count == 0;
        break;
    }
    y[k] = out ? 1.0 : 0.0;
  }
}

}  // namespace blocksim

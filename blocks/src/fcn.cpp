#include "blocksim/blocks/fcn.hpp"

#include <muParser.h>

namespace blocksim {
namespace {

// One run's parser, compiled once, its variables bound to `values` (t, then the inputs).
class FcnWork : public Work {
 public:
  FcnWork(const std::string& expr, const std::vector<std::string>& inputs)
      : values(inputs.size() + 1, 0.0) {
    parser.DefineConst("pi", M_PI);
    parser.DefineConst("e", M_E);
    parser.DefineVar("t", &values[0]);
    for (std::size_t k = 0; k < inputs.size(); ++k) parser.DefineVar(inputs[k], &values[k + 1]);
    if (inputs.size() == 1) parser.DefineVar("u1", &values[1]);
    parser.SetExpr(expr);
    parser.Eval();  // parses now: later calls run the bytecode
  }
  bool save(std::vector<double>&) const override { return true; }  // no state between calls
  bool restore(const double*, std::size_t n) override { return n == 0; }

  mu::Parser parser;
  // Written by calc_output (const) before each evaluation: per run, never shared.
  mutable std::vector<double> values;
};

// muParser reads "u = 3" as an assignment to u and "1, 2" as two results: neither is a value.
void check_one_value(const std::string& expr, const mu::Parser& p) {
  for (std::size_t i = 0; i < expr.size(); ++i)
    if (expr[i] == '=' && (i == 0 || std::string("=<>!").find(expr[i - 1]) == std::string::npos) &&
        (i + 1 == expr.size() || expr[i + 1] != '='))
      throw ParamError("expr",
                       "\"" + expr.substr(0, 80) + "\" assigns a variable (at position " +
                           std::to_string(i) + ")",
                       "write the value itself; == compares");
  if (p.GetNumResults() != 1)
    throw ParamError("expr", "\"" + expr.substr(0, 80) + "\" gives " +
                                 std::to_string(p.GetNumResults()) + " values, not one");
}

}  // namespace

const ParamTable<Fcn::Params>& Fcn::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("expr", &Params::expr,
                  "expression in t and the inputs (u, or u1..uN), muParser syntax")
          .required()
          .integer("inputs", &Params::inputs, "", "number of scalar inputs", check::range(1, 64));
  return t;
}

Fcn::Fcn(const Params& p) : expr_(p.expr), inputs_(p.inputs) {
  declare_no_time_events();
  if (inputs_ < 1 || inputs_ > 64)
    throw ParamError("inputs", "must be in [1, 64], got " + std::to_string(inputs_));
  if (expr_.size() > 10000) throw ParamError("expr", "longer than 10000 characters");
  if (inputs_ == 1) {
    names_.push_back("u");
  } else {
    for (int k = 1; k <= inputs_; ++k) names_.push_back("u" + std::to_string(k));
  }
  std::string vars = "t";
  for (const auto& n : names_) vars += ", " + n;
  try {
    const FcnWork probe(expr_, names_);  // parsed once here: errors now, not at run time
    check_one_value(expr_, probe.parser);
  } catch (const mu::Parser::exception_type& e) {
    throw ParamError("expr",
                     "bad expression \"" + expr_.substr(0, 80) + "\": " + e.GetMsg() +
                         " (position " + std::to_string(e.GetPos()) + ")",
                     "the variables are " + vars);
  }
  for (const auto& n : names_) add_input(n);
  add_output("y");
}

void Fcn::calc_output(const Context& ctx, int, double* y) const {
  const auto& w = ctx.work<FcnWork>();
  w.values[0] = ctx.time();
  for (int k = 0; k < inputs_; ++k) w.values[k + 1] = ctx.in(k);
  y[0] = w.parser.Eval();
}

std::unique_ptr<Work> Fcn::make_work() const { return std::make_unique<FcnWork>(expr_, names_); }

}  // namespace blocksim

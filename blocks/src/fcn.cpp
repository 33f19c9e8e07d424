#include "blocksim/blocks/fcn.hpp"

#include "fcn_program.hpp"

namespace blocksim {
namespace {

// One run's buffers: t and the inputs (the program's variables), and its evaluation stack.
class FcnWork : public Work {
 public:
  FcnWork(int inputs, int stack_size)
      : vars(static_cast<std::size_t>(inputs) + 1), stack(stack_size) {}
  bool save(std::vector<double>&) const override { return true; }  // no state between calls
  bool restore(const double*, std::size_t n) override { return n == 0; }

  // Written by the const calc_* before each evaluation: per run, never shared.
  mutable std::vector<double> vars, stack;
};

// "u = 3" would be an assignment (in muParser's syntax, which the expressions follow).
void check_no_assignment(const std::string& expr) {
  for (std::size_t i = 0; i < expr.size(); ++i)
    if (expr[i] == '=' && (i == 0 || std::string("=<>!").find(expr[i - 1]) == std::string::npos) &&
        (i + 1 == expr.size() || expr[i + 1] != '='))
      throw ParamError("expr",
                       "\"" + expr.substr(0, 80) + "\" assigns a variable (at position " +
                           std::to_string(i) + ")",
                       "write the value itself; == compares");
}

}  // namespace

const ParamTable<Fcn::Params>& Fcn::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("expr", &Params::expr,
                  "expression in t and the inputs (u, or u1..uN), muParser syntax")
          .required()
          .integer("inputs", &Params::inputs, "", "number of scalar inputs", check::range(1, 64))
          .boolean("zero_crossings", &Params::zero_crossings,
                   "locate the discontinuities of comparisons, abs, sign, min, max, floor, ceil, "
                   "round, fix, rint, mod, rem and of && || ! ?: by zero crossings, with modes "
                   "held between them; false: evaluate them exactly (the solver may step over "
                   "them)");
  return t;
}

Fcn::Fcn(const Params& p) : inputs_(p.inputs) {
  if (inputs_ < 1 || inputs_ > 64)
    throw ParamError("inputs", "must be in [1, 64], got " + std::to_string(inputs_));
  if (p.expr.size() > 10000) throw ParamError("expr", "longer than 10000 characters");
  std::vector<fcn::Variable> vars = {{"t", 0}};
  if (inputs_ == 1) {
    vars.push_back({"u", 1});
    vars.push_back({"u1", 1});
  } else {
    for (int k = 1; k <= inputs_; ++k) vars.push_back({"u" + std::to_string(k), k});
  }
  check_no_assignment(p.expr);
  try {
    program_ = std::make_shared<const fcn::Program>(p.expr, vars);
  } catch (const fcn::SyntaxError& e) {
    std::string names = "t";
    for (int k = 1; k <= inputs_; ++k) names += inputs_ == 1 ? ", u" : ", u" + std::to_string(k);
    throw ParamError("expr",
                     "bad expression \"" + p.expr.substr(0, 80) + "\": " + e.what + " (position " +
                         std::to_string(e.position) + ")",
                     "the variables are " + names);
  }
  modes_ = p.zero_crossings && program_->switches() > 0;
  if (modes_) {
    add_discrete_states(std::vector<double>(program_->switches(), 0.0));
    for (const auto& s : program_->switch_info()) {
      add_zero_crossing(s.name + " up");
      add_zero_crossing(s.name + " down");
    }
  } else {
    declare_no_time_events();
  }
  for (int k = 1; k <= inputs_; ++k) add_input(inputs_ == 1 ? "u" : "u" + std::to_string(k));
  add_output("y");
}

double* Fcn::load(const Context& ctx) const {
  double* v = ctx.work<FcnWork>().vars.data();
  v[0] = ctx.time();
  for (int k = 0; k < inputs_; ++k) v[k + 1] = ctx.in(k);
  return v;
}

void Fcn::calc_output(const Context& ctx, int, double* y) const {
  const double* v = load(ctx);
  double* stack = ctx.work<FcnWork>().stack.data();
  y[0] = modes_ ? program_->value(v, ctx.xd(), stack) : program_->exact(v, stack);
}

void Fcn::calc_zero_crossings(const Context& ctx, double* g) const {
  if (modes_) program_->zero_crossings(load(ctx), ctx.xd(), ctx.work<FcnWork>().stack.data(), g);
}

void Fcn::update_modes(EventContext& ctx, bool) const {
  if (modes_) program_->update(load(ctx), ctx.xd_mut(), ctx.work<FcnWork>().stack.data());
}

bool Fcn::modes_stale(const Context& ctx) const {
  return modes_ && program_->stale(load(ctx), ctx.xd(), ctx.work<FcnWork>().stack.data());
}

std::unique_ptr<Work> Fcn::make_work() const {
  return std::make_unique<FcnWork>(inputs_, program_->stack_size());
}

}  // namespace blocksim

#include "blocksim/blocks/sum.hpp"

namespace blocksim {

const ParamTable<Sum::Params>& Sum::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("signs", &Params::signs, "one '+' or '-' per input, '|' as spacer")
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Sum::Sum(const Params& p) : width_(p.width) {
  declare_no_time_events();
  for (char c : p.signs) {
    if (c == '|' || c == ' ') continue;
    if (c != '+' && c != '-')
      throw ParamError("signs", std::string("unexpected character '") + c + "'",
                       "use only '+', '-' and '|', e.g. \"+-\"");
    signs_.push_back(c == '+' ? 1.0 : -1.0);
  }
  if (signs_.empty()) throw ParamError("signs", "needs at least one '+' or '-'");
  if (signs_.size() > 64) throw ParamError("signs", "at most 64 inputs");
  for (std::size_t i = 0; i < signs_.size(); ++i) add_input("u" + std::to_string(i + 1), width_);
  add_output("y", width_);
  for (std::size_t i = 0; i < signs_.size(); ++i)
    declare_diagonal(Of::output(0), Wrt::input(static_cast<int>(i)), width_);
  provide_partials();
  declare_linear();
}

void Sum::calc_partials(const Context&, double* values) const {
  for (std::size_t i = 0; i < signs_.size(); ++i)
    for (int k = 0; k < width_; ++k) *values++ = signs_[i];
}

void Sum::calc_output(const Context& ctx, int, double* y) const {
  for (int k = 0; k < width_; ++k) y[k] = 0.0;
  for (std::size_t i = 0; i < signs_.size(); ++i) {
    const double* u = ctx.input(static_cast<int>(i));
    const double s = signs_[i];
    for (int k = 0; k < width_; ++k) y[k] += s * u[k];
  }
}

}  // namespace blocksim

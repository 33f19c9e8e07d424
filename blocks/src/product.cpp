#include "blocksim/blocks/product.hpp"

namespace blocksim {

const ParamTable<Product::Params>& Product::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("ops", &Params::ops, "one '*' (multiply) or '/' (divide) per input")
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Product::Product(const Params& p) : width_(p.width) {
  declare_no_time_events();
  for (char c : p.ops) {
    if (c == '|' || c == ' ') continue;
    if (c != '*' && c != '/')
      throw ParamError("ops", std::string("unexpected character '") + c + "'",
                       "use only '*', '/' and '|', e.g. \"**/\" for u1 * u2 / u3");
    divide_.push_back(c == '/' ? 1 : 0);
  }
  if (divide_.empty()) throw ParamError("ops", "needs at least one '*' or '/'");
  if (divide_.size() > 64) throw ParamError("ops", "at most 64 inputs");
  check_port_width(width_);
  for (std::size_t i = 0; i < divide_.size(); ++i) add_input("u" + std::to_string(i + 1), width_);
  add_output("y", width_);
  for (std::size_t i = 0; i < divide_.size(); ++i)
    declare_diagonal(Of::output(0), Wrt::input(static_cast<int>(i)), width_);
  provide_partials();
}

// dy/du_i = (the product of the other factors) * (1, or -1 / u_i^2 for a divisor), in the order
// calc_output multiplies (no division by a factor, which may be 0).
void Product::calc_partials(const Context& ctx, double* values) const {
  const int n = static_cast<int>(divide_.size());
  for (int i = 0; i < n; ++i) {
    const double* ui = ctx.input(i);
    for (int k = 0; k < width_; ++k) {
      double d = 1.0;
      for (int j = 0; j < n; ++j) {
        const double uj = ctx.input(j)[k];
        if (j == i) {
          if (divide_[j]) d = -d / (ui[k] * ui[k]);
        } else if (divide_[j]) {
          d /= uj;
        } else {
          d *= uj;
        }
      }
      *values++ = d;
    }
  }
}

void Product::calc_output(const Context& ctx, int, double* y) const {
  for (int k = 0; k < width_; ++k) y[k] = 1.0;
  for (std::size_t i = 0; i < divide_.size(); ++i) {
    const double* u = ctx.input(static_cast<int>(i));
    if (divide_[i]) {
      for (int k = 0; k < width_; ++k) y[k] /= u[k];
    } else {
      for (int k = 0; k < width_; ++k) y[k] *= u[k];
    }
  }
}

}  // namespace blocksim

#include "blocksim/blocks/mux.hpp"

#include <algorithm>

#include "support.hpp"

namespace blocksim {

const ParamTable<Mux::Params>& Mux::param_table() {
  static const auto t = ParamTable<Params>().vector(
      "widths", &Params::widths, "", "width of each input, in port order", check::width());
  return t;
}

Mux::Mux(const Params& p) : widths_(support::parse_widths(p.widths)) {
  declare_no_time_events();
  int width = 0;
  for (std::size_t i = 0; i < widths_.size(); ++i) {
    add_input("u" + std::to_string(i + 1), widths_[i]);
    width += widths_[i];
  }
  add_output("y", width);
  int offset = 0;
  for (std::size_t i = 0; i < widths_.size(); ++i) {
    declare_diagonal(Of::output(0, offset), Wrt::input(static_cast<int>(i)), widths_[i]);
    offset += widths_[i];
  }
  provide_partials();
  declare_linear();
}

void Mux::calc_partials(const Context&, double* values) const {
  int n = 0;
  for (int w : widths_) n += w;
  std::fill(values, values + n, 1.0);
}

void Mux::calc_output(const Context& ctx, int, double* y) const {
  for (std::size_t i = 0; i < widths_.size(); ++i) {
    const double* u = ctx.input(static_cast<int>(i));
    for (int k = 0; k < widths_[i]; ++k) *y++ = u[k];
  }
}

}  // namespace blocksim

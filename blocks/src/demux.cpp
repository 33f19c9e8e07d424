#include "blocksim/blocks/demux.hpp"

#include <algorithm>

#include "support.hpp"

namespace blocksim {

const ParamTable<Demux::Params>& Demux::param_table() {
  static const auto t = ParamTable<Params>().vector(
      "widths", &Params::widths, "", "width of each output, in port order", check::width());
  return t;
}

Demux::Demux(const Params& p) : widths_(support::parse_widths(p.widths)) {
  declare_no_time_events();
  int width = 0;
  for (int w : widths_) {
    offsets_.push_back(width);
    width += w;
  }
  add_input("u", width);
  for (std::size_t i = 0; i < widths_.size(); ++i)
    add_output("y" + std::to_string(i + 1), widths_[i]);
  for (std::size_t i = 0; i < widths_.size(); ++i)
    declare_diagonal(Of::output(static_cast<int>(i)), Wrt::input(0, offsets_[i]), widths_[i]);
  provide_partials();
  declare_linear();
}

void Demux::calc_partials(const Context&, double* values) const {
  int n = 0;
  for (int w : widths_) n += w;
  std::fill(values, values + n, 1.0);
}

void Demux::calc_output(const Context& ctx, int port, double* y) const {
  const double* u = ctx.input(0) + offsets_[port];
  for (int k = 0; k < widths_[port]; ++k) y[k] = u[k];
}

}  // namespace blocksim

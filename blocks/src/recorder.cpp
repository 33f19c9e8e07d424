#include "blocksim/blocks/recorder.hpp"

#include <string>

namespace blocksim {

const ParamTable<Recorder::Params>& Recorder::param_table() {
  static const auto t =
      ParamTable<Params>().integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Recorder::Recorder(const Params& p) : width_(p.width) {
  declare_no_time_events();
  check_port_width(width_);
  add_input("u", width_);
  add_output("y", width_);
  declare_diagonal(Of::output(0), Wrt::input(0), width_);
  provide_partials();
}

void Recorder::calc_partials(const Context&, double* values) const {
  for (int k = 0; k < width_; ++k) values[k] = 1.0;
}

void Recorder::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  for (int k = 0; k < width_; ++k) y[k] = u[k];
}

}  // namespace blocksim

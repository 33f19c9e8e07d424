#include "blocksim/blocks/sine.hpp"

#include <cmath>

namespace blocksim {

const ParamTable<Sine::Params>& Sine::param_table() {
  static const auto t = ParamTable<Params>()
                            .number("amplitude", &Params::amplitude, "", "peak deviation from bias")
                            .number("frequency", &Params::frequency, "rad/s", "angular frequency")
                            .number("phase", &Params::phase, "rad", "phase at t = 0")
                            .number("bias", &Params::bias, "", "constant offset");
  return t;
}

Sine::Sine(const Params& p) : p_(p) {
  declare_no_time_events();
  add_output("y", 1, Feedthrough::none());
}

void Sine::calc_output(const Context& ctx, int, double* y) const {
  y[0] = p_.bias + p_.amplitude * std::sin(p_.frequency * ctx.time() + p_.phase);
}

}  // namespace blocksim

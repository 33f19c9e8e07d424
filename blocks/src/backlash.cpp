#include "blocksim/blocks/backlash.hpp"

#include <algorithm>

namespace blocksim {

const ParamTable<Backlash::Params>& Backlash::param_table() {
  using P = Params;
  static const auto t =
      ParamTable<P>()
          .number("deadband", &P::deadband, "", "total play between the contacts",
                  check::nonnegative())
          .number("initial", &P::initial, "", "y[-1], and the output before the first hit")
          .number("sample_time", &P::sample_time, "s", "sampling period", check::positive())
          .required()
          .number("offset", &P::offset, "s", "time of the first hit", check::nonnegative())
          .integer("width", &P::width, "", "signal width", check::width());
  return t;
}

// The hold's ports, state (the output, initially `initial`) and sample time.
Backlash::Backlash(const Params& p)
    : ZeroOrderHold(SampledParams{p.sample_time, p.offset, p.initial, p.width}),
      half_(0.5 * p.deadband) {}

void Backlash::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* y = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) y[k] = std::clamp(y[k], u[k] - half_, u[k] + half_);
}

}  // namespace blocksim

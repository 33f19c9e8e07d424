#include "blocksim/blocks/rate_limiter.hpp"

#include <algorithm>

namespace blocksim {

const ParamTable<RateLimiter::Params>& RateLimiter::param_table() {
  using P = Params;
  static const auto t =
      ParamTable<P>()
          .number("rising_rate", &P::rising_rate, "1/s", "largest rate of increase",
                  check::positive())
          .number("falling_rate", &P::falling_rate, "1/s", "largest rate of decrease (< 0)")
          .number("sample_time", &P::sample_time, "s", "sampling period", check::positive())
          .required()
          .number("offset", &P::offset, "s", "time of the first hit", check::nonnegative())
          .number("initial", &P::initial, "", "y[-1], and the output before the first hit")
          .integer("width", &P::width, "", "signal width", check::width());
  return t;
}

namespace {
SampledParams hold_params(const RateLimiter::Params& p) {
  if (!(p.falling_rate < 0.0))
    throw ParamError("falling_rate", "must be < 0, got " + format_number(p.falling_rate),
                     "a falling rate is negative: -1 lets y fall by 1 per second");
  return {p.sample_time, p.offset, p.initial, p.width};
}
}  // namespace

// The hold's ports, state (the output, initially `initial`) and sample time.
RateLimiter::RateLimiter(const Params& p)
    : ZeroOrderHold(hold_params(p)),
      up_(p.rising_rate * p.sample_time),
      down_(p.falling_rate * p.sample_time) {}

void RateLimiter::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* y = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) y[k] += std::clamp(u[k] - y[k], down_, up_);
}

}  // namespace blocksim

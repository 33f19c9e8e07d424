#include "blocksim/blocks/zero_order_hold.hpp"

#include <cmath>
#include <vector>

#include "support.hpp"

namespace blocksim {

// Discrete states: held[0..w), then the time of the last hit and the re-captures at it.
const ParamTable<ZeroOrderHold::Params>& ZeroOrderHold::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("sample_time", &Params::sample_time, "s", "sampling period", check::positive())
          .required()
          .number("offset", &Params::offset, "s", "time of the first hit", check::nonnegative())
          .number("initial", &Params::initial, "", "output before the first hit")
          .integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}

ZeroOrderHold::ZeroOrderHold(const Params& p) : width_(p.width) {
  // sample_time, offset and width are checked by add_input / add_sample_time.
  add_input("u", width_);
  add_output("y", width_, Feedthrough::none());
  std::vector<double> xd(width_, p.initial);
  xd.push_back(-kInfinity);
  xd.push_back(0.0);
  add_discrete_states(xd);
  add_sample_time(p.sample_time, p.offset);
}

void ZeroOrderHold::calc_output(const Context& ctx, int, double* y) const {
  const double* held = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = held[k];
}

void ZeroOrderHold::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* xd = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) xd[k] = u[k];
  xd[width_] = ctx.time();
  xd[width_ + 1] = 0.0;
}

double ZeroOrderHold::next_time_event(const Context& ctx) const {
  const double* xd = ctx.xd();
  if (ctx.time() != xd[width_]) return kInfinity;
  const double* u = ctx.input(0);
  for (int k = 0; k < width_; ++k)
    if (xd[k] != u[k]) return support::refresh_time(ctx.time());
  return kInfinity;
}

void ZeroOrderHold::on_time_event(EventContext& ctx) const {
  double* xd = ctx.xd_mut();
  if (xd[width_ + 1] >= support::kMaxRecaptures)
    throw SolverError("ZeroOrderHold: the input still changes after " +
                          format_number(support::kMaxRecaptures) +
                          " re-samplings at the hit at t = " + format_number(ctx.time()),
                      "the hold passes its input through at a hit, so a loop through it needs "
                      "another delay: use a UnitDelay in the loop",
                      ctx.time());
  const double* u = ctx.input(0);
  for (int k = 0; k < width_; ++k) xd[k] = u[k];
  xd[width_ + 1] += 1.0;
}

}  // namespace blocksim

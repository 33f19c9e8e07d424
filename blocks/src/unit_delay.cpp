#include "blocksim/blocks/unit_delay.hpp"

#include <cmath>
#include <vector>

#include "support.hpp"

namespace blocksim {

// Discrete states: out[0..w), stored[w..2w), then the time of the last hit and the re-captures.
const ParamTable<UnitDelay::Params>& UnitDelay::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("sample_time", &Params::sample_time, "s", "sampling period", check::positive())
          .required()
          .number("offset", &Params::offset, "s", "time of the first hit", check::nonnegative())
          .number("initial", &Params::initial, "", "output until the second hit")
          .integer("width", &Params::width, "", "signal width", check::at_least(1));
  return t;
}

UnitDelay::UnitDelay(const Params& p) : width_(p.width) {
  // sample_time, offset and width are checked by add_input / add_sample_time.
  add_input("u", width_);
  add_output("y", width_, Feedthrough::none());
  std::vector<double> xd(2 * width_, p.initial);
  xd.push_back(-kInfinity);
  xd.push_back(0.0);
  add_discrete_states(xd);
  add_sample_time(p.sample_time, p.offset);
}

void UnitDelay::calc_output(const Context& ctx, int, double* y) const {
  const double* out = ctx.xd();
  for (int k = 0; k < width_; ++k) y[k] = out[k];
}

void UnitDelay::on_sample_hit(int, EventContext& ctx) const {
  const double* u = ctx.input(0);
  double* xd = ctx.xd_mut();
  for (int k = 0; k < width_; ++k) {
    xd[k] = xd[width_ + k];  // the output becomes the input stored at the previous hit
    xd[width_ + k] = u[k];
  }
  xd[2 * width_] = ctx.time();
  xd[2 * width_ + 1] = 0.0;
}

double UnitDelay::next_time_event(const Context& ctx) const {
  const double* xd = ctx.xd();
  if (ctx.time() != xd[2 * width_]) return kInfinity;
  const double* u = ctx.input(0);
  for (int k = 0; k < width_; ++k)
    if (xd[width_ + k] != u[k]) return support::refresh_time(ctx.time());
  return kInfinity;
}

void UnitDelay::on_time_event(EventContext& ctx) const {
  double* xd = ctx.xd_mut();
  if (xd[2 * width_ + 1] >= support::kMaxRecaptures)
    throw SolverError("UnitDelay: the input still changes after " +
                          format_number(support::kMaxRecaptures) +
                          " re-samplings at the hit at t = " + format_number(ctx.time()),
                      "another sampled block upstream does not settle at this instant", ctx.time());
  const double* u = ctx.input(0);
  for (int k = 0; k < width_; ++k) xd[width_ + k] = u[k];
  xd[2 * width_ + 1] += 1.0;
}

}  // namespace blocksim

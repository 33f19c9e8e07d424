#include "blocksim/blocks/variable_transport_delay.hpp"

#include <algorithm>

#include "blocksim/blocks/switching.hpp"
#include "delay_work.hpp"
#include "support.hpp"

namespace blocksim {

using support::DelayWork;

const ParamTable<VariableTransportDelay::Params>& VariableTransportDelay::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("max_delay", &Params::max_delay, "s",
                  "largest delay: d is clamped to [0, max_delay]; bounds the history kept",
                  check::positive())
          .number("initial", &Params::initial, "", "output while t - d < t0")
          .integer("width", &Params::width, "", "signal width", check::width())
          .string("interpolation", &Params::interpolation, "between recorded points",
                  check::one_of({"cubic", "linear"}));
  return t;
}

VariableTransportDelay::VariableTransportDelay(const Params& p)
    : p_(p), cubic_(p.interpolation == "cubic") {
  declare_no_time_events();
  if (!(p.max_delay > 0) || !std::isfinite(p.max_delay))
    throw ParamError("max_delay", "must be finite and > 0, got " + format_number(p.max_delay));
  add_input("u", p.width);
  add_input("d");
  add_output("y", p.width, Feedthrough::inputs({1}));
  add_zero_crossing("release", Crossing::Rising);
  request_step_hook(/*reads_outputs=*/false);
  limit_step(p.max_delay);
  for (int k = 0; k < p.width; ++k) declare_partial(Of::output(0, k), Wrt::input(1));
  provide_partials();
}

std::unique_ptr<Work> VariableTransportDelay::make_work() const {
  return std::make_unique<DelayWork>(p_.width);
}

namespace {
double lookup_time(const Context& ctx, double max_delay) {
  return ctx.time() - std::clamp(ctx.in(1), 0.0, max_delay);
}
}  // namespace

void VariableTransportDelay::eval(const Context& ctx, double* y, double* dy) const {
  const bool inside = ctx.in(1) > 0.0 && ctx.in(1) < p_.max_delay;
  const bool read = ctx.work<DelayWork>().lookup(lookup_time(ctx, p_.max_delay), cubic_, p_.initial,
                                                 p_.width, y, dy);
  if (dy)  // dy/dd = -u'(t - d) where d is not clamped and the history is read
    for (int k = 0; k < p_.width; ++k) dy[k] = inside && read ? -dy[k] : 0.0;
}

void VariableTransportDelay::calc_output(const Context& ctx, int, double* y) const {
  eval(ctx, y, nullptr);
}

void VariableTransportDelay::calc_partials(const Context& ctx, double* values) const {
  // values: dy_k/dd, k < width. The lookup writes y and then the slope over it (no scratch).
  eval(ctx, values, values);
}

void VariableTransportDelay::calc_zero_crossings(const Context& ctx, double* g) const {
  const auto& w = ctx.work<DelayWork>();
  // The held side is negative: an exact zero (d = 0 at the jump itself) is still held.
  g[0] = w.jumps.empty() ? 1.0
                         : switching::tie(lookup_time(ctx, p_.max_delay) - w.jumps.front(), -1.0);
}

void VariableTransportDelay::on_zero_crossing(int, bool, EventContext& ctx) const {
  auto& w = ctx.work_mut<DelayWork>();
  const double tq = lookup_time(ctx, p_.max_delay);
  while (!w.jumps.empty() && w.jumps.front() < tq) {
    w.released = w.jumps.front();
    w.jumps.pop_front();
  }
}

void VariableTransportDelay::on_step_accepted(const Context& ctx, Work& work) const {
  static_cast<DelayWork&>(work).record(ctx.time(), ctx.input(0), p_.width,
                                       ctx.time() - p_.max_delay);
}

}  // namespace blocksim

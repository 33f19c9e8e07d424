#include "blocksim/blocks/transport_delay.hpp"

#include <algorithm>
#include <cmath>

#include "delay_work.hpp"

namespace blocksim {

using support::DelayWork;

const ParamTable<TransportDelay::Params>& TransportDelay::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("delay", &Params::delay, "s", "time delay", check::nonnegative())
          .number("initial", &Params::initial, "", "output while t < t0 + delay")
          .integer("width", &Params::width, "", "signal width", check::width())
          .string("interpolation", &Params::interpolation, "between recorded points",
                  check::one_of({"cubic", "linear"}));
  return t;
}

TransportDelay::TransportDelay(const Params& p) : p_(p), cubic_(p.interpolation == "cubic") {
  add_input("u", p.width);
  add_output("y", p.width, p.delay > 0 ? Feedthrough::none() : Feedthrough::all());
  if (p.delay > 0) {
    request_step_hook(/*reads_outputs=*/false);
    limit_step(p.delay);
  }
  // delay = 0: y = u; otherwise y reads only the recorded history (no current input or state).
  if (p.delay == 0) declare_diagonal(Of::output(0), Wrt::input(0), p.width);
  provide_partials();
}

void TransportDelay::calc_partials(const Context&, double* values) const {
  if (p_.delay == 0) std::fill(values, values + p_.width, 1.0);
}

std::unique_ptr<Work> TransportDelay::make_work() const {
  return std::make_unique<DelayWork>(p_.width);
}

void TransportDelay::calc_output(const Context& ctx, int, double* y) const {
  const double* u = ctx.input(0);
  if (p_.delay == 0) {
    std::copy(u, u + p_.width, y);
    return;
  }
  const auto& w = ctx.work<DelayWork>();
  double tq = ctx.time() - p_.delay;
  // t - delay rounds: at the release event t = t_e + delay it must read t_e itself.
  const double eps = 1e-12 * std::max(1.0, std::fabs(ctx.time()));
  if (tq < w.released && tq >= w.released - eps) tq = w.released;
  w.lookup(tq, cubic_, p_.initial, p_.width, y);
}

double TransportDelay::next_time_event(const Context& ctx) const {
  if (p_.delay == 0) return kInfinity;
  const auto& w = ctx.work<DelayWork>();
  return w.jumps.empty() ? kInfinity : w.jumps.front() + p_.delay;
}

void TransportDelay::on_time_event(EventContext& ctx) const {
  auto& w = ctx.work_mut<DelayWork>();
  if (w.jumps.empty()) return;
  w.released = w.jumps.front();
  w.jumps.pop_front();
}

void TransportDelay::on_step_accepted(const Context& ctx, Work& work) const {
  static_cast<DelayWork&>(work).record(ctx.time(), ctx.input(0), p_.width, ctx.time() - p_.delay);
}

}  // namespace blocksim

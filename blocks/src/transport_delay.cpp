#include "blocksim/blocks/transport_delay.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "blocksim/blocks/delay_line.hpp"

namespace blocksim {
namespace {

struct DelayWork : Work {
  explicit DelayWork(int width) : line(width) {}
  DelayLine line;
  std::deque<double> jumps;      // input jump times not yet released at the output
  double released = -kInfinity;  // the last jump released
  double t0 = 0.0;

  // [line..., number of jumps, jumps..., released, t0]
  bool save(std::vector<double>& out) const override {
    line.save(out);
    out.push_back(static_cast<double>(jumps.size()));
    out.insert(out.end(), jumps.begin(), jumps.end());
    out.push_back(released);
    out.push_back(t0);
    return true;
  }
  bool restore(const double* data, std::size_t n) override {
    std::size_t pos = 0;
    if (!line.restore(data, n, pos) || pos == n) return false;
    const double count = data[pos++];
    if (!(count >= 0 && count == std::floor(count) && count + 2 == double(n - pos))) return false;
    const auto k = static_cast<std::size_t>(count);
    for (std::size_t i = 0; i < k; ++i)
      if (!std::isfinite(data[pos + i])) return false;
    jumps.assign(data + pos, data + pos + k);
    released = data[pos + k];
    t0 = data[pos + k + 1];
    return !std::isnan(released) && released < kInfinity && std::isfinite(t0);
  }
};

}  // namespace

const ParamTable<TransportDelay::Params>& TransportDelay::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("delay", &Params::delay, "s", "time delay", check::nonnegative())
          .number("initial", &Params::initial, "", "output while t < t0 + delay")
          .integer("width", &Params::width, "", "signal width", check::at_least(1))
          .string("interpolation", &Params::interpolation, "between recorded points",
                  check::one_of({"cubic", "linear"}));
  return t;
}

TransportDelay::TransportDelay(const Params& p) : p_(p), cubic_(p.interpolation == "cubic") {
  add_input("u", p.width);
  add_output("y", p.width, p.delay > 0 ? Feedthrough::none() : Feedthrough::all());
  if (p.delay > 0) {
    request_step_hook();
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
  if (w.line.empty() || tq < w.t0 || (!w.jumps.empty() && w.jumps.front() == w.t0 && tq >= w.t0)) {
    std::fill(y, y + p_.width, p_.initial);  // before the first value arrives
    return;
  }
  if (!w.jumps.empty() && tq >= w.jumps.front()) {
    w.line.left_value(w.jumps.front(), y);  // hold until the jump's event releases it
    return;
  }
  w.line.value(tq, cubic_, y);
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
  auto& w = static_cast<DelayWork&>(work);
  const double t = ctx.time();
  const double* u = ctx.input(0);
  if (w.line.empty()) {
    w.t0 = t;
    w.line.push(t, u);
    w.jumps.push_back(t);  // the output switches from `initial` to u(t0) at t0 + delay
    return;
  }
  if (t == w.line.back_time()) {  // called again after an event
    // Always split the history here, so that slopes are estimated on each side of a kink.
    const bool jumped = !std::equal(u, u + p_.width, w.line.back_value());
    w.line.push(t, u);
    if (jumped && (w.jumps.empty() || w.jumps.back() != t)) w.jumps.push_back(t);
    return;
  }
  w.line.push(t, u);
  w.line.prune(t - p_.delay);
}

}  // namespace blocksim

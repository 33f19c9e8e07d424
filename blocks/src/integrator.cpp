#include "blocksim/blocks/integrator.hpp"

#include <cmath>

#include "blocksim/blocks/switching.hpp"

namespace blocksim {

const ParamTable<Integrator::Params>& Integrator::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("x0", &Params::x0, "", "initial state (its length is the width)")
          .number("lower", &Params::lower, "", "lower limit of the state (-inf: none)",
                  check::extended())
          .number("upper", &Params::upper, "", "upper limit of the state (inf: none)",
                  check::extended())
          .string("reset", &Params::reset, "reset x to x0 on this edge of input `reset`",
                  check::one_of({"none", "rising", "falling", "either"}))
          .string("reset_to", &Params::reset_to,
                  "x0: a reset sets x to x0; input: to input `x_reset` at the edge (needs reset)",
                  check::one_of({"x0", "input"}));
  return t;
}

Integrator::Integrator(const Params& p)
    : width_(static_cast<int>(p.x0.size())),
      x0_(p.x0),
      lower_(p.lower),
      upper_(p.upper),
      has_lower_(std::isfinite(p.lower)),
      has_upper_(std::isfinite(p.upper)),
      limited_(has_lower_ || has_upper_),
      per_((has_lower_ ? 1 : 0) + (has_upper_ ? 1 : 0)),
      reset_(Reset::None),
      side_(0) {
  if (width_ < 1) throw ParamError("x0", "must have at least one element");
  if (std::isnan(lower_) || std::isnan(upper_) || !(lower_ < upper_))
    throw ParamError(
        "upper",
        "must be greater than lower = " + format_number(lower_) + ", got " + format_number(upper_),
        "use -inf / inf for a one-sided limit");
  for (int k = 0; k < width_; ++k)
    if (!(x0_[k] >= lower_ && x0_[k] <= upper_))
      throw ParamError("x0", "x0[" + std::to_string(k) + "] = " + format_number(x0_[k]) +
                                 " lies outside [lower, upper] = [" + format_number(lower_) + ", " +
                                 format_number(upper_) + "]");
  if (p.reset == "rising") {
    reset_ = Reset::Rising;
  } else if (p.reset == "falling") {
    reset_ = Reset::Falling;
  } else if (p.reset == "either") {
    reset_ = Reset::Either;
  } else if (p.reset != "none") {
    throw ParamError("reset",
                     "must be one of none, rising, falling, either, got \"" + p.reset + "\"");
  }

  add_input("u", width_);
  if (reset_ != Reset::None) add_input("reset", 1);
  if (p.reset_to == "input") {
    if (reset_ == Reset::None)
      throw ParamError("reset_to", "\"input\" needs a reset edge to apply it",
                       "set reset to \"rising\", \"falling\" or \"either\"");
    reset_input_ = static_cast<int>(inputs().size());
    add_input("x_reset", width_);
  } else if (p.reset_to != "x0") {
    throw ParamError("reset_to", "must be x0 or input, got \"" + p.reset_to + "\"");
  }
  add_output("y", width_, Feedthrough::none());
  add_states(p.x0);
  if (limited_) add_discrete_states(std::vector<double>(width_, 0.0));
  if (reset_ != Reset::None) side_ = add_discrete_states({0.0});
  for (int k = 0; k < width_; ++k) {
    if (has_upper_) add_zero_crossing(switching::element_name("upper", k, width_));
    if (has_lower_) add_zero_crossing(switching::element_name("lower", k, width_));
  }
  if (reset_ != Reset::None) add_zero_crossing("reset");
  declare_diagonal(Of::output(0), Wrt::state(0), width_);      // dy/dx = 1
  declare_diagonal(Of::derivative(0), Wrt::input(0), width_);  // d(dx/dt)/du = 1, 0 when held
  provide_partials();
  if (!limited_) declare_linear();  // x' = u, y = x (a reset only jumps x)
  if (!limited_ && reset_ == Reset::None) declare_no_time_events();  // no mode to refresh
}

void Integrator::calc_partials(const Context& ctx, double* values) const {
  for (int i = 0; i < width_; ++i) values[i] = 1.0;
  const double* m = limited_ ? ctx.xd() : nullptr;
  for (int i = 0; i < width_; ++i) values[width_ + i] = !limited_ || m[i] == 0.0 ? 1.0 : 0.0;
}

void Integrator::calc_output(const Context& ctx, int, double* y) const {
  const double* x = ctx.x();
  for (int i = 0; i < width_; ++i) y[i] = x[i];
}

void Integrator::calc_derivatives(const Context& ctx, double* dx) const {
  const double* u = ctx.input(0);
  if (!limited_) {
    for (int i = 0; i < width_; ++i) dx[i] = u[i];
    return;
  }
  const double* m = ctx.xd();
  for (int i = 0; i < width_; ++i) dx[i] = m[i] == 0.0 ? u[i] : 0.0;
}

void Integrator::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* x = ctx.x();
  const double* u = ctx.input(0);
  const double* m = ctx.xd();
  if (limited_) {
    for (int k = 0; k < width_; ++k) {
      double* gk = g + k * per_;
      if (has_upper_)
        *gk++ = m[k] > 0 ? switching::tie(u[k], 1.0) : switching::tie(x[k] - upper_, -1.0);
      if (has_lower_)
        *gk = m[k] < 0 ? switching::tie(u[k], -1.0) : switching::tie(x[k] - lower_, 1.0);
    }
  }
  // r = 0 counts as the non-positive side, so landing exactly on 0 from above is an edge too.
  if (reset_ != Reset::None) g[width_ * per_] = switching::tie(ctx.in(1), -1.0);
}

int Integrator::limit_mode(double x, double u, int m) const {
  if (has_upper_ && x >= upper_) return (u > 0 || (u == 0 && m > 0)) ? 1 : 0;
  if (has_lower_ && x <= lower_) return (u < 0 || (u == 0 && m < 0)) ? -1 : 0;
  return 0;
}

bool Integrator::mode_agrees(int m, double u) const {
  if (m > 0) return u >= 0;
  if (m < 0) return u <= 0;
  return true;  // a free element reaching a limit is a zero crossing, never a jump
}

void Integrator::settle(EventContext& ctx, int k) const {
  double* x = ctx.x_mut();
  double* m = ctx.xd_mut();
  if (x[k] > upper_) x[k] = upper_;
  if (x[k] < lower_) x[k] = lower_;
  m[k] = limit_mode(x[k], ctx.input(0)[k], static_cast<int>(m[k]));
}

void Integrator::apply_reset_edge(EventContext& ctx, bool rising) const {
  double* xd = ctx.xd_mut();
  xd[side_] = rising ? 1.0 : 0.0;
  if ((rising && reset_ == Reset::Falling) || (!rising && reset_ == Reset::Rising)) return;
  double* x = ctx.x_mut();
  const double* to = reset_input_ >= 0 ? ctx.input(reset_input_) : x0_.data();
  for (int k = 0; k < width_; ++k) x[k] = to[k];
  if (limited_)
    for (int k = 0; k < width_; ++k) settle(ctx, k);
}

void Integrator::on_zero_crossing(int index, bool rising, EventContext& ctx) const {
  if (reset_ != Reset::None && index == width_ * per_) {
    apply_reset_edge(ctx, rising);
    return;
  }
  settle(ctx, index / per_);
}

void Integrator::initialize(EventContext& ctx) const {
  if (reset_ != Reset::None) ctx.xd_mut()[side_] = ctx.in(1) > 0 ? 1.0 : 0.0;
  if (limited_)
    for (int k = 0; k < width_; ++k) settle(ctx, k);
}

double Integrator::next_time_event(const Context& ctx) const {
  const double* xd = ctx.xd();
  if (reset_ != Reset::None && (ctx.in(1) > 0 ? 1.0 : 0.0) != xd[side_])
    return switching::refresh_time(ctx.time());
  if (limited_) {
    const double* u = ctx.input(0);
    for (int k = 0; k < width_; ++k)
      if (!mode_agrees(static_cast<int>(xd[k]), u[k])) return switching::refresh_time(ctx.time());
  }
  return kInfinity;
}

void Integrator::on_time_event(EventContext& ctx) const {
  if (reset_ != Reset::None) {
    const double side = ctx.in(1) > 0 ? 1.0 : 0.0;
    if (side != ctx.xd()[side_]) apply_reset_edge(ctx, side > 0);
  }
  if (limited_)
    for (int k = 0; k < width_; ++k) settle(ctx, k);
}

}  // namespace blocksim

#include "stick_slip_mass.hpp"

#include "blocksim/errors.hpp"

using namespace blocksim;

const ParamTable<StickSlipMass::Params>& StickSlipMass::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("mass", &Params::mass, "kg", "mass", check::positive())
          .number("kinetic", &Params::kinetic, "N",
                  "kinetic (Coulomb) friction force while sliding", check::nonnegative())
          .number("breakaway", &Params::breakaway, "N",
                  "static friction limit: the force that starts a stuck mass (>= kinetic)")
          .number("v0", &Params::v0, "m/s", "initial velocity");
  return t;
}

// [event-calc]
StickSlipMass::StickSlipMass(const Params& p)
    : p_(p), static_band_{-p.breakaway, p.breakaway, switching::Ties::Keep} {
  if (!(p.breakaway >= p.kinetic))
    throw ParamError(
        "breakaway",
        "must be >= kinetic = " + format_number(p.kinetic) + ", got " + format_number(p.breakaway),
        "a mass that breaks away must accelerate, not stick again at once");
  add_input("F");
  add_output("v", 1, Feedthrough::none());
  add_states({p.v0});
  add_discrete_states({0.0});  // the mode, set from v0 and F in initialize()
  add_zero_crossing("stop");
  add_zero_crossing("break_fwd");  // static_band_'s hi, then lo
  add_zero_crossing("break_back");
  declare_partial(Of::derivative(0), Wrt::input(0));  // values[0]
  declare_partial(Of::output(0), Wrt::state(0));      // values[1]
  provide_partials();
}

// The mode for velocity v and force F in mode m: sliding on while v keeps its direction; at rest
// (or just through 0, where "stop" fires) stuck unless |F| > breakaway, a tie holding it.
int StickSlipMass::mode_for(double v, double force, int m) const {
  if (m != 0 && v * m > 0) return m;
  return static_band_.mode_for(force, 0);
}

void StickSlipMass::calc_derivatives(const Context& ctx, double* dx) const {
  const double s = ctx.xd()[0];  // the mode picks the branch: smooth between events
  dx[0] = s == 0.0 ? 0.0 : (ctx.in(0) - p_.kinetic * s) / p_.mass;
}

void StickSlipMass::calc_zero_crossings(const Context& ctx, double* g) const {
  const double s = ctx.xd()[0];
  if (s != 0.0) {  // sliding: watch v; a constant on the stuck side for the breakaway pair
    g[0] = switching::tie(ctx.x()[0], s);
    g[1] = -1.0;
    g[2] = 1.0;
  } else {  // stuck: watch F against +-breakaway; "stop" cannot fire
    g[0] = 1.0;
    static_band_.zero_crossings(ctx.in(0), 0.0, g + 1);
  }
}
// [event-calc]

// [event-handlers]
// Every event re-derives the mode from v and F; entering "stuck" puts v at exactly 0.
void StickSlipMass::update_mode(EventContext& ctx) const {
  const int m = mode_for(ctx.x()[0], ctx.in(0), static_cast<int>(ctx.xd()[0]));
  ctx.xd_mut()[0] = m;
  if (m == 0) ctx.x_mut()[0] = 0.0;
}

void StickSlipMass::initialize(EventContext& ctx) const {
  const double v = ctx.x()[0];
  ctx.xd_mut()[0] = v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0;
  update_mode(ctx);
}
void StickSlipMass::on_zero_crossing(int, bool, EventContext& ctx) const { update_mode(ctx); }
void StickSlipMass::on_time_event(EventContext& ctx) const { update_mode(ctx); }

// A jump of F at another block's event (a Step) can leave the mode stale: refresh it at once.
double StickSlipMass::next_time_event(const Context& ctx) const {
  const int m = static_cast<int>(ctx.xd()[0]);
  return switching::refresh_when(mode_for(ctx.x()[0], ctx.in(0), m) != m, ctx.time());
}
// [event-handlers]

void StickSlipMass::calc_output(const Context& ctx, int, double* y) const { y[0] = ctx.x()[0]; }

void StickSlipMass::calc_partials(const Context& ctx, double* values) const {
  values[0] = ctx.xd()[0] == 0.0 ? 0.0 : 1.0 / p_.mass;
  values[1] = 1.0;
}

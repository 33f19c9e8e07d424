#include "blocksim/blocks/hit_crossing.hpp"

namespace blocksim {

Crossing parse_crossing(const std::string& text, const std::string& param) {
  if (text == "rising") return Crossing::Rising;
  if (text == "falling") return Crossing::Falling;
  if (text == "either") return Crossing::Either;
  throw ParamError(param, "must be \"rising\", \"falling\" or \"either\", got \"" + text + "\"");
}

const ParamTable<HitCrossing::Params>& HitCrossing::param_table() {
  static const auto t = ParamTable<Params>()
                            .number("level", &Params::level, "", "level to detect")
                            .string("direction", &Params::direction, "which crossings count",
                                    check::one_of({"rising", "falling", "either"}));
  return t;
}

HitCrossing::HitCrossing(const Params& p) : level_(p.level) {
  declare_no_time_events();
  add_input("u");
  add_output("count", 1, Feedthrough::none());
  add_output("t_last", 1, Feedthrough::none());
  add_discrete_states({0.0, 0.0});
  add_zero_crossing("level", parse_crossing(p.direction, "direction"));
  provide_partials();  // the output is a discrete state: no continuous dependence
}

void HitCrossing::calc_output(const Context& ctx, int port, double* y) const {
  y[0] = ctx.xd()[port];
}

void HitCrossing::calc_zero_crossings(const Context& ctx, double* g) const {
  g[0] = ctx.in(0) - level_;
}

void HitCrossing::on_zero_crossing(int, bool, EventContext& ctx) const {
  double* xd = ctx.xd_mut();
  xd[0] += 1.0;
  xd[1] = ctx.time();
}

}  // namespace blocksim

#include "blocksim/blocks/min_max.hpp"

#include <string>
#include <vector>

#include "blocksim/blocks/switching.hpp"

namespace blocksim {

const ParamTable<MinMax::Params>& MinMax::param_table() {
  static const auto t =
      ParamTable<Params>()
          .string("function", &Params::function, "min or max", check::one_of({"min", "max"}))
          .integer("inputs", &Params::inputs, "", "number of inputs (1: over the elements of u)",
                   check::range(1, 64))
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

MinMax::MinMax(const Params& p)
    : sign_(p.function == "max" ? 1.0 : -1.0),
      one_input_(p.inputs == 1),
      outputs_(one_input_ ? 1 : p.width),
      candidates_(one_input_ ? p.width : p.inputs) {
  if (one_input_) {
    add_input("u", p.width);
  } else {
    for (int i = 0; i < p.inputs; ++i) add_input("u" + std::to_string(i + 1), p.width);
  }
  add_output("y", outputs_);
  add_discrete_states(std::vector<double>(outputs_, 0.0));
  for (int k = 0; k < outputs_; ++k)
    for (int j = 0; j < candidates_; ++j) {
      const std::string port = "u" + std::to_string(j + 1);
      add_zero_crossing(one_input_ ? switching::element_name("u", j, p.width)
                                   : switching::element_name(port.c_str(), k, p.width));
      // values[k * candidates_ + j] = dy[k] / d(candidate j)
      declare_partial(Of::output(0, k), one_input_ ? Wrt::input(0, j) : Wrt::input(j, k));
    }
  provide_partials();
}

double MinMax::score(const Context& ctx, int k, int j) const {
  return sign_ * (one_input_ ? ctx.input(0)[j] : ctx.input(j)[k]);
}

int MinMax::select(const Context& ctx, int k, int current) const {
  int best = current;
  double best_score = score(ctx, k, current);
  for (int j = 0; j < candidates_; ++j) {
    const double s = score(ctx, k, j);
    if (s > best_score) best = j, best_score = s;
  }
  return best;
}

void MinMax::calc_output(const Context& ctx, int, double* y) const {
  const double* m = ctx.xd();
  for (int k = 0; k < outputs_; ++k) y[k] = sign_ * score(ctx, k, static_cast<int>(m[k]));
}

void MinMax::calc_partials(const Context& ctx, double* values) const {
  const double* m = ctx.xd();
  for (int k = 0; k < outputs_; ++k)
    for (int j = 0; j < candidates_; ++j) *values++ = j == static_cast<int>(m[k]) ? 1.0 : 0.0;
}

// g >= 0 while the selected candidate is at least as good as j; a tie stays on its side.
void MinMax::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* m = ctx.xd();
  for (int k = 0; k < outputs_; ++k) {
    const int sel = static_cast<int>(m[k]);
    const double best = score(ctx, k, sel);
    for (int j = 0; j < candidates_; ++j)
      *g++ = j == sel ? 1.0 : switching::tie(best - score(ctx, k, j), 1.0);
  }
}

// keep: the current selection stays on a tie; at the start the lowest index wins among equal
// candidates.
void MinMax::update_modes(EventContext& ctx, bool keep) const {
  double* m = ctx.xd_mut();
  for (int k = 0; k < outputs_; ++k) {
    const int current = static_cast<int>(m[k]);
    const int best = select(ctx, k, 0);
    m[k] = keep && score(ctx, k, current) == score(ctx, k, best) ? current : best;
  }
}

// Stale when some candidate is strictly better than the selected one (a jump carried it past).
bool MinMax::modes_stale(const Context& ctx) const {
  const double* m = ctx.xd();
  bool stale = false;
  for (int k = 0; k < outputs_ && !stale; ++k)
    stale = select(ctx, k, static_cast<int>(m[k])) != static_cast<int>(m[k]);
  return stale;
}

}  // namespace blocksim

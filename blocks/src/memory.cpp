#include "blocksim/blocks/memory.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace blocksim {
namespace {

// The two values y takes around the latest accepted point t_last: `held` at t <= t_last (the
// output of the step that ended there), `latest` (u at t_last) after it.
struct MemoryWork : Work {
  MemoryWork(int width, double initial) : latest(width, initial), held(width, initial) {}
  double t_last = -kInfinity;
  std::vector<double> latest, held;

  bool save(std::vector<double>& out) const override {  // [t_last, latest..., held...]
    out.push_back(t_last);
    out.insert(out.end(), latest.begin(), latest.end());
    out.insert(out.end(), held.begin(), held.end());
    return true;
  }
  bool restore(const double* d, std::size_t n) override {
    const std::size_t w = latest.size();
    if (n != 1 + 2 * w || std::isnan(d[0]) || d[0] == kInfinity) return false;
    if (!std::all_of(d + 1, d + n, [](double v) { return std::isfinite(v); })) return false;
    t_last = d[0];
    std::copy(d + 1, d + 1 + w, latest.begin());
    std::copy(d + 1 + w, d + n, held.begin());
    return true;
  }
};

}  // namespace

const ParamTable<Memory::Params>& Memory::param_table() {
  static const auto t =
      ParamTable<Params>()
          .number("initial", &Params::initial, "", "the output at the start (before any step)")
          .integer("width", &Params::width, "", "signal width", check::width());
  return t;
}

Memory::Memory(const Params& p) : initial_(p.initial), width_(p.width) {
  declare_no_time_events();
  add_input("u", width_);  // checks the width
  add_output("y", width_, Feedthrough::none());
  request_step_hook(/*reads_outputs=*/false);
  provide_partials();  // y is held between accepted points: no continuous dependence
}

std::unique_ptr<Work> Memory::make_work() const {
  return std::make_unique<MemoryWork>(width_, initial_);
}

void Memory::calc_output(const Context& ctx, int, double* y) const {
  const auto& w = ctx.work<MemoryWork>();
  const std::vector<double>& v = ctx.time() > w.t_last ? w.latest : w.held;
  std::copy(v.begin(), v.end(), y);
}

// A new accepted point moves the previous one's input into `held`; a second call at the same
// instant (after an event) only replaces `latest` by the post-event input.
void Memory::on_step_accepted(const Context& ctx, Work& work) const {
  auto& w = static_cast<MemoryWork&>(work);
  const double t = ctx.time();
  if (t > w.t_last) {
    w.held.swap(w.latest);
    w.t_last = t;
  }
  const double* u = ctx.input(0);
  std::copy(u, u + width_, w.latest.begin());
}

}  // namespace blocksim

#include "blocksim/blocks/lookup_modes.hpp"

#include "lookup_axis.hpp"

namespace blocksim {

LookupModes::LookupModes() = default;
LookupModes::~LookupModes() = default;

int LookupModes::add_axis(std::unique_ptr<support::LookupAxis> axis) {
  axes_.push_back(std::move(axis));
  return static_cast<int>(axes_.size()) - 1;
}

void LookupModes::watch(int axis, int port, int index, const std::string& name) {
  watches_.push_back({axis, port, index});
  add_discrete_states({0.0});
  add_zero_crossing(name + "lower");
  add_zero_crossing(name + "upper");
}

void LookupModes::calc_zero_crossings(const Context& ctx, double* g) const {
  const double* m = ctx.xd();
  for (std::size_t k = 0; k < watches_.size(); ++k) {
    const Watch& w = watches_[k];
    axes_[w.axis]->crossings(input_of(ctx, w), static_cast<int>(m[k]), g + 2 * k);
  }
}

void LookupModes::on_zero_crossing(int index, bool, EventContext& ctx) const {
  const Watch& w = watches_[index / 2];
  double* m = ctx.xd_mut() + index / 2;
  *m = axes_[w.axis]->mode_for(input_of(ctx, w), static_cast<int>(*m));
}

void LookupModes::initialize(EventContext& ctx) const { on_time_event(ctx); }

double LookupModes::next_time_event(const Context& ctx) const {
  const double* m = ctx.xd();
  for (std::size_t k = 0; k < watches_.size(); ++k) {
    const Watch& w = watches_[k];
    if (!axes_[w.axis]->agrees(static_cast<int>(m[k]), input_of(ctx, w)))
      return switching::refresh_time(ctx.time());
  }
  return kInfinity;
}

void LookupModes::on_time_event(EventContext& ctx) const {
  double* m = ctx.xd_mut();
  for (std::size_t k = 0; k < watches_.size(); ++k) {
    const Watch& w = watches_[k];
    m[k] = axes_[w.axis]->mode_for(input_of(ctx, w), static_cast<int>(m[k]));
  }
}

}  // namespace blocksim

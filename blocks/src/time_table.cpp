#include "blocksim/blocks/time_table.hpp"

#include <algorithm>

#include "support.hpp"

namespace blocksim {

const ParamTable<TimeTable::Params>& TimeTable::param_table() {
  static const auto t =
      ParamTable<Params>()
          .vector("time", &Params::time, "s", "breakpoint times, strictly increasing")
          .required()
          .vector("values", &Params::values, "", "output at each breakpoint")
          .required();
  return t;
}

TimeTable::TimeTable(const Params& p)
    : time_(p.time), values_(p.values), n_(static_cast<int>(p.time.size())) {
  if (time_.empty()) throw ParamError("time", "must have at least one breakpoint");
  if (values_.size() != time_.size())
    throw ParamError("values", "must have as many elements as time (" +
                                   std::to_string(time_.size()) + "), got " +
                                   std::to_string(values_.size()));
  for (int i = 1; i < n_; ++i)
    if (!(time_[i] > time_[i - 1]))
      throw ParamError("time",
                       "must be strictly increasing, but time[" + std::to_string(i) +
                           "] = " + format_number(time_[i]) + " follows time[" +
                           std::to_string(i - 1) + "] = " + format_number(time_[i - 1]),
                       "a jump needs two breakpoints a short time apart");
  slope_.assign(time_.size(), 0.0);
  for (int i = 0; i + 1 < n_; ++i)
    slope_[i] = (values_[i + 1] - values_[i]) / (time_[i + 1] - time_[i]);
  add_output("y", 1, Feedthrough::none());
  add_discrete_states({-1.0});
}

int TimeTable::segment_at(double t) const {
  return static_cast<int>(std::upper_bound(time_.begin(), time_.end(), t) - time_.begin()) - 1;
}

void TimeTable::calc_output(const Context& ctx, int, double* y) const {
  const int i = static_cast<int>(ctx.xd()[0]);
  if (i < 0) {
    y[0] = values_[0];
  } else {
    y[0] = values_[i] + slope_[i] * (ctx.time() - time_[i]);  // slope_[n-1] = 0: held
  }
}

void TimeTable::initialize(EventContext& ctx) const {
  ctx.xd_mut()[0] = static_cast<double>(segment_at(ctx.time()));
}

double TimeTable::next_time_event(const Context& ctx) const {
  const int next = static_cast<int>(ctx.xd()[0]) + 1;
  return next < n_ ? time_[next] : kInfinity;
}

void TimeTable::on_time_event(EventContext& ctx) const {
  double* seg = ctx.xd_mut();
  seg[0] += 1.0;
  while (seg[0] + 1.0 < n_ && time_[static_cast<int>(seg[0]) + 1] <= ctx.time()) seg[0] += 1.0;
}

}  // namespace blocksim

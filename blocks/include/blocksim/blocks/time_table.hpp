// TimeTable: a signal given by breakpoints, linearly interpolated.
//
//   y = values[0]                                                   for t <= time[0],
//   y = values[i] + (values[i+1] - values[i]) (t - time[i]) / (time[i+1] - time[i])
//                                                                   for time[i] <= t < time[i+1],
//   y = values[n-1]                                                 for t >= time[n-1].
//
// Every breakpoint is a time event, so the solver stops on each corner and never integrates
// across one. A discrete state holds the current segment: trial evaluations use that segment's
// line (smooth), and at a breakpoint the output is values[i] exactly.
//
// | ports   | outputs: y (no inputs)                                                  |
// | params  | time [s]: strictly increasing vector (required); values: same length     |
// |         | (required)                                                              |
// | states  | discrete: segment i (-1 before time[0], n-1 from time[n-1] on)            |
#pragma once

#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class TimeTable : public Block {
 public:
  static constexpr const char* kType = "TimeTable";
  static constexpr const char* kDoc =
      "Signal from (time, value) breakpoints, linearly interpolated, held outside.";
  struct Params {
    std::vector<double> time;
    std::vector<double> values;
  };
  static const ParamTable<Params>& param_table();
  explicit TimeTable(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  int segment_at(double t) const;  // last i with time[i] <= t, or -1
  std::vector<double> time_, values_, slope_;
  int n_;
};

}  // namespace blocksim

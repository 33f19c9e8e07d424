// FromTable: a signal from arrays or a CSV file, y(t) = the table at t (width = its columns).
//
// Times t[0] < ... < t[n-1] (n >= 2) and values V (n x width, row i at t[i]):
//   linear: y = (1 - w) V[i] + w V[i+1],  w = (t - t[i]) / (t[i+1] - t[i]),  t[i] <= t < t[i+1];
//   zoh:    y = V[i]  (held until the next time; right-continuous).
// Outside [t[0], t[n-1]]: extrapolation "hold" keeps the end row (y = V[0] before t[0], V[n-1]
// from t[n-1] on), "linear" continues the end segments' lines (zoh: holds), "zero" gives 0
// before t[0] and from t[n-1] on (so the last row is a right limit that is never output).
//
// The table comes from `time` and `values`, or from `file`: a CSV file with a header row
// "t,name1,...,nameW" and one row per time (read once at construction; at most 64 MiB and 1e6
// rows; a malformed file is a ParamError naming the file and the line). A relative path is
// resolved against the current working directory (write an absolute path in a diagram that is
// run from elsewhere). A flat `values` array of one value per time is one column.
//
// Every time t[i] is a time event, so the solver stops on each corner and jump and never
// integrates across one. A discrete state holds the current segment (as TimeTable's), so trial
// evaluations use that segment's formula (smooth); the interpolation is the lookup tables'
// (blocks/src/lookup_axis.hpp).
//
// Partials: none (no inputs, no continuous states): an empty pattern.
//
// | ports   | outputs: y (width = columns of values / of the file after t)                 |
// | params  | time [s] (strictly increasing, >= 2), values (n x width); or file (CSV path);   |
// |         | interpolation = linear/zoh; extrapolation = hold/linear/zero                  |
// | states  | discrete: segment i (-1 before time[0], n-1 from time[n-1] on)                  |
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {
namespace support {
class LookupAxis;
}

class FromTable : public Block {
 public:
  static constexpr const char* kType = "FromTable";
  static constexpr const char* kDoc =
      "Signal from a table of times and values (arrays or a CSV file), linear or zoh, with "
      "hold/linear/zero extrapolation; every time a time event.";
  struct Params {
    std::vector<double> time;
    Eigen::MatrixXd values;
    std::string file;
    std::string interpolation = "linear";
    std::string extrapolation = "hold";
  };
  static const ParamTable<Params>& param_table();
  explicit FromTable(const Params& p);
  ~FromTable() override;
  void calc_output(const Context& ctx, int port, double* y) const override;
  void initialize(EventContext& ctx) const override;
  double next_time_event(const Context& ctx) const override;
  void on_time_event(EventContext& ctx) const override;

 private:
  std::unique_ptr<support::LookupAxis> axis_;
  Eigen::MatrixXd values_;  // n x width
  bool zoh_, zero_;
};

}  // namespace blocksim

// Demux: splits one wide signal into parts, [y1; y2; ...; yn] = u.
//
// Partials: dy_i/du = 1 on the part of u that y_i holds.
//
// | ports   | inputs: u (sum of widths); outputs: y1..yn (widths[i])   |
// | params  | widths: vector of whole numbers >= 1 = [1, 1]             |
// | states  | none                                                      |
#pragma once

#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Demux : public Block {
 public:
  static constexpr const char* kType = "Demux";
  static constexpr const char* kDoc = "Splits input u into outputs y1..yn of the given widths.";
  struct Params {
    std::vector<double> widths{1.0, 1.0};
  };
  static const ParamTable<Params>& param_table();
  explicit Demux(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  std::vector<int> widths_;
  std::vector<int> offsets_;  // first element of output i in u
};

}  // namespace blocksim

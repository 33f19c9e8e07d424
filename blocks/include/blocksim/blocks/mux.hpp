// Mux: concatenates signals into one wide signal, y = [u1; u2; ...; un].
//
// Partials: dy/du_i = 1 on the block of y that holds u_i.
//
// | ports   | inputs: u1..un (widths[i]); outputs: y (sum of widths)   |
// | params  | widths: vector of whole numbers >= 1 = [1, 1]             |
// | states  | none                                                      |
#pragma once

#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Mux : public Block {
 public:
  static constexpr const char* kType = "Mux";
  static constexpr const char* kDoc = "Concatenates inputs u1..un into one signal y.";
  struct Params {
    std::vector<double> widths{1.0, 1.0};
  };
  static const ParamTable<Params>& param_table();
  explicit Mux(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  std::vector<int> widths_;
};

}  // namespace blocksim

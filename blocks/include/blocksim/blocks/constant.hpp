// Constant: y = value.
//
// | ports   | outputs: y (width = len(value))                  |
// | params  | value: vector, default [1]                       |
// | states  | none                                             |
#pragma once

#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Constant : public Block {
 public:
  static constexpr const char* kType = "Constant";
  static constexpr const char* kDoc = "Constant output: y = value.";
  struct Params {
    std::vector<double> value{1.0};
  };
  static const ParamTable<Params>& param_table();
  explicit Constant(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;

 private:
  std::vector<double> value_;
};

}  // namespace blocksim

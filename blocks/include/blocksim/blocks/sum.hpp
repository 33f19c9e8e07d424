// Sum: y = s_1 u1 + s_2 u2 + ... with signs s_i from `signs` ("+-+"; '|' is a spacer).
//
// Partials: dy/du_i = s_i (element-wise: the diagonal of each input).
//
// | ports   | inputs: u1..un (width); outputs: y (width)            |
// | params  | signs: string = "++"; width: integer = 1              |
// | states  | none                                                  |
#pragma once

#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Sum : public Block {
 public:
  static constexpr const char* kType = "Sum";
  static constexpr const char* kDoc = "Sum of inputs with signs, e.g. \"+-\" for u1 - u2.";
  struct Params {
    std::string signs = "++";
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Sum(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  std::vector<double> signs_;
  int width_;
};

}  // namespace blocksim

// Product: element-wise product and quotient of the inputs, one operator per input from `ops`:
//
//   y = (u1 op1) (u2 op2) ... with '*' multiplying and '/' dividing, starting from 1,
//
// e.g. ops = "**/" gives y = u1 u2 / u3, and ops = "/" gives y = 1 / u1. Division by an exact
// zero gives inf (or NaN for 0 / 0); the engine's NaN/Inf check stops the run naming this block.
//
// Partials (element-wise): dy/du_i = the product of the other factors, times -1 / u_i^2 for
// a '/' input (computed as a product, never dividing by u_i for a '*' input).
//
// | ports   | inputs: u1..un (width); outputs: y (width)                        |
// | params  | ops: string = "**" ('*' or '/' per input, '|' as spacer);          |
// |         | width: integer = 1                                                  |
// | states  | none                                                                |
#pragma once

#include <string>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Product : public Block {
 public:
  static constexpr const char* kType = "Product";
  static constexpr const char* kDoc = "Element-wise product of inputs; \"**/\" gives u1 * u2 / u3.";
  struct Params {
    std::string ops = "**";
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Product(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;

 private:
  std::vector<char> divide_;  // per input: 1 divides, 0 multiplies
  int width_;
};

}  // namespace blocksim

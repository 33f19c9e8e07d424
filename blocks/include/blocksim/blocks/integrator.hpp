// Integrator: dx/dt = u, y = x, x(t0) = x0.
//
// | ports   | inputs: u (width); outputs: y (width, no feedthrough)  |
// | params  | x0: vector = [0] (its length sets the width)           |
// | states  | continuous: x (width)                                  |
#pragma once

#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Integrator : public Block {
 public:
  static constexpr const char* kType = "Integrator";
  static constexpr const char* kDoc = "Integrator: dx/dt = u, y = x.";
  struct Params {
    std::vector<double> x0{0.0};
  };
  static const ParamTable<Params>& param_table();
  explicit Integrator(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;

 private:
  int width_;
};

}  // namespace blocksim

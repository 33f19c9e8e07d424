// Derivative: filtered derivative y = s / (tau s + 1) u, element-wise.
//
//   dx/dt = (u - x) / tau,   y = (u - x) / tau,   x(t0) = u(t0),
//
// i.e. x is u through a first-order lag and y = dx/dt. Starting from x(t0) = u(t0) gives
// y(t0) = 0, and y = 0 throughout for a constant input. Smaller tau is closer to du/dt and
// stiffer.
//
// Partials: dy/du = d(dx/dt)/du = 1 / tau,  dy/dx = d(dx/dt)/dx = -1 / tau (diagonals).
//
// | ports   | inputs: u (width); outputs: y (width, feedthrough from u)  |
// | params  | tau [s] = 0.01 (> 0); width = 1                             |
// | states  | continuous: x (width), the lagged input                     |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Derivative : public Block {
 public:
  static constexpr const char* kType = "Derivative";
  static constexpr const char* kDoc = "Filtered derivative: y = s / (tau s + 1) u, y(t0) = 0.";
  struct Params {
    double tau = 0.01;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Derivative(const Params& p);
  void calc_output(const Context& ctx, int port, double* y) const override;
  void calc_partials(const Context& ctx, double* values) const override;
  void calc_derivatives(const Context& ctx, double* dx) const override;
  void initialize(EventContext& ctx) const override;

 private:
  double inv_tau_;
  int width_;
};

}  // namespace blocksim

// RateLimitedLag: a first-order actuator whose speed is limited.
//
//   x' = sat((u - x) / tau, -rate, rate),   y = x
//
// Zero crossings where (u - x) / tau meets +-rate let the solver stop exactly at the corners.
//
// | ports   | inputs: u; outputs: y (no feedthrough)                   |
// | params  | tau > 0 [s] = 0.2, rate > 0 [1/s] = 4, x0 = 0              |
// | states  | continuous: x                                             |
#pragma once

#include "blocksim/block.hpp"
#include "blocksim/params.hpp"

// [tutorial-block]
class RateLimitedLag : public blocksim::Block {
 public:
  static constexpr const char* kType = "RateLimitedLag";
  static constexpr const char* kDoc = "First-order lag with a rate limit: x' = sat((u - x)/tau).";
  struct Params {
    double tau = 0.2;
    double rate = 4.0;
    double x0 = 0.0;
  };
  static const blocksim::ParamTable<Params>& param_table();
  explicit RateLimitedLag(const Params& p);

  void calc_output(const blocksim::Context& ctx, int port, double* y) const override;
  void calc_derivatives(const blocksim::Context& ctx, double* dx) const override;
  void calc_zero_crossings(const blocksim::Context& ctx, double* g) const override;
  void calc_partials(const blocksim::Context& ctx, double* values) const override;

 private:
  void declare_jacobian();
  Params p_;
};
// [tutorial-block]

// RateLimiter: the output follows u with its rate of change limited, sampled every sample_time
// (Simulink's discrete-time form), element-wise.
//
//   y[k] = y[k-1] + clamp(u(t_k) - y[k-1], falling_rate * Ts, rising_rate * Ts),
//   t_k = offset + k Ts (Ts = sample_time), y[-1] = initial; y holds y[k] for t_k <= t < t_k+1
//   and is `initial` before the first hit.
//
// Why sampled. A continuous rate limiter is exact only with modes "tracking" (y = u) and
// "ramping" (y' = rising_rate or falling_rate); leaving "tracking" happens where u' passes a
// limit, and no block sees u' (a Derivative would differentiate numerically). The usual
// substitute y' = clamp(K (u - y), falling_rate, rising_rate) with a large K is stiff and lags
// u by 1/K, so it is not offered. The sampled form is exact for its definition and has no zero
// crossings: its only events are the sample hits. It is a ZeroOrderHold with another update at
// the hits (it derives from it): y reads only its state, so between hits it does not feed
// through from u; at a hit it reads u(t_k), including the new value of another block sampled at
// the same instant.
//
// Partials: none (y is a discrete state): an empty pattern.
//
// | ports   | inputs: u (width); outputs: y (width, no feedthrough)                               |
// | params  | rising_rate [1/s] = 1 (> 0), falling_rate [1/s] = -1 (< 0); sample_time [s] (> 0, |
// |         | required), offset [s] = 0 (>= 0), initial = 0; width = 1 | | states  | discrete:
// output (width)                                                              |
#pragma once

#include "blocksim/blocks/zero_order_hold.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class RateLimiter : public ZeroOrderHold {
 public:
  static constexpr const char* kType = "RateLimiter";
  static constexpr const char* kDoc =
      "Rate limiter, sampled: y[k] = y[k-1] + clamp(u[k] - y[k-1], falling_rate Ts, rising_rate "
      "Ts).";
  struct Params {
    double rising_rate = 1.0;
    double falling_rate = -1.0;
    double sample_time = 0.0;  // required, > 0
    double offset = 0.0;
    double initial = 0.0;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit RateLimiter(const Params& p);
  void on_sample_hit(int sample, EventContext& ctx) const override;

 private:
  double up_, down_;  // the largest step up (> 0) and down (< 0) per sample
};

}  // namespace blocksim

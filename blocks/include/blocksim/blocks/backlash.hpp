// Backlash: play between an input and an output, sampled every sample_time, element-wise.
//
//   y[k] = clamp(y[k-1], u(t_k) - deadband / 2, u(t_k) + deadband / 2),
//   t_k = offset + k Ts, y[-1] = initial; y holds y[k] for t_k <= t < t_k+1 and is `initial`
//   before the first hit.
//
// The output moves only when the input pushes it: engaged up (y = u - deadband / 2) while u
// rises past the upper contact, engaged down (y = u + deadband / 2) while it falls past the lower
// one, disengaged (held) in between.
//
// Why sampled. In continuous time, leaving the engaged mode happens where u turns back (a local
// extremum of u, a zero of u'), and no block sees u': zero crossings can locate the contacts,
// where u - y = +-deadband / 2, but not the release, so a continuous form would be exact only for
// monotone pieces of u whose extrema are known. The sampled form is exact for its definition and
// its only events are the sample hits. It is a ZeroOrderHold with another update at the hits (it
// derives from it): y reads only its state, so between hits it does not feed through from u.
//
// Partials: none (y is a discrete state): an empty pattern.
//
// | ports   | inputs: u (width); outputs: y (width, no feedthrough)                            |
// | params  | deadband = 1 (>= 0), initial = 0; sample_time [s] (> 0, required), offset [s] = 0 |
// |         | (>= 0); width = 1                                                                  |
// | states  | discrete: output (width)                                                           |
#pragma once

#include "blocksim/blocks/zero_order_hold.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

class Backlash : public ZeroOrderHold {
 public:
  static constexpr const char* kType = "Backlash";
  static constexpr const char* kDoc =
      "Backlash (play), sampled: y[k] = clamp(y[k-1], u[k] - deadband/2, u[k] + deadband/2).";
  struct Params {
    double deadband = 1.0;
    double initial = 0.0;
    double sample_time = 0.0;  // required, > 0
    double offset = 0.0;
    int width = 1;
  };
  static const ParamTable<Params>& param_table();
  explicit Backlash(const Params& p);
  void on_sample_hit(int sample, EventContext& ctx) const override;

 private:
  double half_;  // deadband / 2
};

}  // namespace blocksim

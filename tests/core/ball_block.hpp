// A ball dropped from h0 as one custom block (the events and Zeno tests):
//     h' = v, v' = -g;   at h = 0 (falling) h <- 0, v <- -e v.
// Its impacts: t_1 = sqrt(2 h0 / g), then gaps 2 e^k v_1 / g (v_1 = sqrt(2 g h0)), accumulating
// at t* = sqrt(2 h0 / g) (1 + 2e / (1 - e)).
#pragma once

#include "blocksim/block.hpp"

namespace blocksim::test_blocks {

inline constexpr double kG = 9.81;

class Ball : public Block {
 public:
  Ball(double h0, double e) : e_(e) {
    add_output("h", 1, Feedthrough::none());
    add_states({h0, 0.0});
    add_zero_crossing("ground", Crossing::Falling);
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.x()[0]; }
  void calc_derivatives(const Context& ctx, double* dx) const override {
    dx[0] = ctx.x()[1];
    dx[1] = -kG;
  }
  void calc_zero_crossings(const Context& ctx, double* g) const override { g[0] = ctx.x()[0]; }
  void on_zero_crossing(int, bool, EventContext& ctx) const override {
    double* x = ctx.x_mut();
    x[0] = 0.0;
    x[1] = -e_ * x[1];
  }

 private:
  double e_;
};

}  // namespace blocksim::test_blocks

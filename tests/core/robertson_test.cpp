// Robertson's chemical kinetics, CVODE's classic stiff example (cvRoberts_dns), as a custom
// block. Reference values from the SUNDIALS example output (rtol 1e-4; printed to 5 digits).
#include <gtest/gtest.h>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"

using namespace blocksim;

namespace {

// y1' = -0.04 y1 + 1e4 y2 y3;  y2' = 0.04 y1 - 1e4 y2 y3 - 3e7 y2^2;  y3' = 3e7 y2^2
class Robertson : public Block {
 public:
  Robertson() {
    add_output("y", 3, Feedthrough::none());
    add_states({1.0, 0.0, 0.0});
  }
  void calc_output(const Context& ctx, int, double* y) const override {
    for (int i = 0; i < 3; ++i) y[i] = ctx.x()[i];
  }
  void calc_derivatives(const Context& ctx, double* dx) const override {
    const double* y = ctx.x();
    dx[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    dx[2] = 3e7 * y[1] * y[1];
    dx[1] = -dx[0] - dx[2];
  }
};

}  // namespace

TEST(Robertson, MatchesCvodeReferenceValues) {
  Diagram d;
  d.add_block("rob", std::make_shared<Robertson>(), "Robertson");
  SimOptions opt;
  opt.t_end = 4e10;
  opt.output_times = {0.4, 4e10};
  opt.rtol = 1e-6;
  opt.atol = 1e-14;
  const Result r = simulate(d, opt);
  ASSERT_EQ(r.t.size(), 2u);
  const auto& y = r.get("rob.y").data;
  // t = 0.4: 9.8517e-01 3.3864e-05 1.4794e-02
  EXPECT_NEAR(y[0], 9.8517e-01, 1e-5);
  EXPECT_NEAR(y[1], 3.3864e-05, 1e-9);
  EXPECT_NEAR(y[2], 1.4794e-02, 1e-6);
  // t = 4e10: 5.2083e-08 2.0833e-13 1.0000e+00
  EXPECT_NEAR(y[3], 5.2083e-08, 1e-11);
  EXPECT_NEAR(y[4], 2.0833e-13, 1e-16);
  EXPECT_NEAR(y[5], 1.0, 1e-5);
  EXPECT_LT(r.stats.steps, 5000);  // stiff: BDF takes few steps over 4e10 s
}

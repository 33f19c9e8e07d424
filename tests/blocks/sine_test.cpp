// Sine: output against cos(w t + phase - pi/2), and its integral through an Integrator against
// the closed form, with parameter errors.
#include "blocksim/blocks/sine.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {
const double kPi = std::acos(-1.0);
}

TEST(Sine, OutputMatchesClosedForm) {
  Diagram d;
  d.add("Sine", "s", {{"amplitude", 2.0}, {"frequency", 3.0}, {"phase", 0.5}, {"bias", -1.0}});
  SimOptions opt;
  opt.t_end = 5.0;
  opt.output_step = 0.01;
  const Result r = simulate(d, opt);
  const auto y = r.column("s.y");
  ASSERT_EQ(y.size(), 501u);
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], -1.0 + 2.0 * std::cos(3.0 * r.t[i] + 0.5 - kPi / 2), 1e-14) << r.t[i];
  EXPECT_TRUE(r.events.empty());
}

TEST(Sine, IntegralMatchesClosedForm) {
  // int_0^t A sin(w s + p) + b ds = A (cos p - cos(w t + p)) / w + b t.
  Diagram d;
  d.add("Sine", "s", {{"amplitude", 1.5}, {"frequency", 2.0}, {"phase", 0.25}, {"bias", 0.5}});
  d.add("Integrator", "i");
  d.connect("s.y", "i.u");
  SimOptions opt;
  opt.t_end = 10.0;
  opt.output_step = 0.1;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  const Result r = simulate(d, opt);
  const auto x = r.column("i.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    // CVODE's global error at rtol = 1e-10 grows to a few 1e-8 over these 10 s.
    EXPECT_NEAR(x[i], 1.5 * (std::cos(0.25) - std::cos(2.0 * t + 0.25)) / 2.0 + 0.5 * t, 1e-7)
        << "t = " << t;
  }
}

TEST(Sine, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Sine", "s", {{"frequncy", 2.0}}), ParamError, "block \"s\" (type Sine)",
                   "parameter \"frequncy\": unknown parameter", "did you mean \"frequency\"?");
  EXPECT_THROW_MSG(d.add("Sine", "s", {{"amplitude", "1"}}), ParamError,
                   "parameter \"amplitude\": expected a number, got string \"1\"");
}

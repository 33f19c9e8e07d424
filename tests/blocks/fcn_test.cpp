// Fcn: expressions in t and the inputs against closed forms, an integrator fed by sin(t)
// against 1 - cos(t), the engine's numeric partials through it, concurrent runs of one model,
// syntax errors and unknown variables with muParser's message and position.
#include "blocksim/blocks/fcn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "blocksim/diagram.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Fcn, ThreeInputsAndTimeAgainstTheClosedForm) {
  Diagram d;
  d.add("Sine", "a");
  d.add("Ramp", "b", {{"slope", 0.5}});
  d.add("Constant", "c", {{"value", {-2.0}}});
  d.add("Fcn", "f", {{"expr", "sin(u1) + 2*u2*t - u3^2 + (t > 1 ? pi : 0)"}, {"inputs", 3}});
  d.connect("a.y", "f.u1");
  d.connect("b.y", "f.u2");
  d.connect("c.y", "f.u3");
  SimOptions o;
  o.t_end = 2.0;
  o.output_step = 0.1;
  const Result r = simulate(d, o);
  const auto y = r.column("f.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(y[i], std::sin(std::sin(t)) + t * t - 4.0 + (t > 1 ? M_PI : 0.0), 1e-14)
        << "t = " << t;
  }
}

TEST(Fcn, IntegratorOfSinTIsOneMinusCos) {
  Diagram d;
  d.add("Constant", "zero", {{"value", {0.0}}});
  d.add("Fcn", "f", {{"expr", "sin(t) + 0*u1"}});  // u1 aliases a single input u
  d.add("Integrator", "i");
  d.connect("zero.y", "f.u");
  d.connect("f.y", "i.u");
  const Result r = simulate(d, tight_options(10.0, 0.1));
  const auto x = r.column("i.y");
  double worst = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    worst = std::max(worst, std::fabs(x[i] - (1.0 - std::cos(r.t[i]))));
  EXPECT_LT(worst, 1e-7);  // measured 1.9e-8: the integrator's global error at rtol 1e-10
}

TEST(Fcn, NonlinearFeedbackThroughNumericPartials) {
  // x' = -x^3 / 2 through Fcn: x = 1 / sqrt(1 + t) from x(0) = 1 (stiff-free, BDF with the
  // engine's numeric differentiation of the block).
  Diagram d;
  d.add("Integrator", "x", {{"x0", {1.0}}});
  d.add("Fcn", "f", {{"expr", "-u^3 / 2"}});
  d.connect("x.y", "f.u");
  d.connect("f.y", "x.u");
  const Result r = simulate(d, tight_options(5.0, 0.5));
  const auto x = r.column("x.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(x[i], 1.0 / std::sqrt(1.0 + r.t[i]), 1e-8) << "t = " << r.t[i];
}

TEST(Fcn, ConcurrentRunsOfOneModelEachHaveTheirOwnParser) {
  Diagram d;
  d.add("Sine", "s");
  d.add("Fcn", "f", {{"expr", "u * u + t"}});
  d.add("Integrator", "i");
  d.connect("s.y", "f.u");
  d.connect("f.y", "i.u");
  const Model m(d);
  const SimOptions o = tight_options(3.0, 0.01);
  const Result ref = simulate(m, o);
  std::vector<Result> out(4);
  std::vector<std::thread> threads;
  for (auto& r : out) threads.emplace_back([&] { r = simulate(m, o); });
  for (auto& t : threads) t.join();
  for (const auto& r : out) EXPECT_EQ(r.column("i.y"), ref.column("i.y"));
  // int sin^2 + t = t/2 - sin(2t)/4 + t^2/2
  EXPECT_NEAR(ref.column("i.y").back(), 1.5 - std::sin(6.0) / 4 + 4.5, 1e-7);  // measured 3e-8
}

TEST(Fcn, SyntaxErrorsAndUnknownVariables) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Fcn", "f", {{"expr", "sin(u"}}), ParamError, "block \"f\" (type Fcn)",
                   "parameter \"expr\": bad expression \"sin(u\"", "position",
                   "the variables are t, u");
  EXPECT_THROW_MSG(d.add("Fcn", "f", {{"expr", "u1 + x"}, {"inputs", 2}}), ParamError,
                   "bad expression \"u1 + x\"", "\"x\"", "position 5",
                   "the variables are t, u1, u2");
  EXPECT_THROW_MSG(d.add("Fcn", "f", {{"expr", "u3"}, {"inputs", 2}}), ParamError, "\"u3\"");
  EXPECT_THROW_MSG(d.add("Fcn", "f", {{"expr", "u = 3"}}), ParamError, "assigns a variable");
  EXPECT_THROW_MSG(d.add("Fcn", "f", {{"expr", "u, 3"}}), ParamError, "gives 2 values, not one");
  EXPECT_THROW_MSG(d.add("Fcn", "f", Json::object()), ParamError,
                   "parameter \"expr\": missing required parameter");
  EXPECT_THROW_MSG(d.add("Fcn", "f", {{"expr", "u"}, {"inputs", 0}}), ParamError,
                   "parameter \"inputs\"");
  // Comparisons are not assignments.
  EXPECT_NO_THROW(d.add("Fcn", "ok", {{"expr", "(u == 1) + (u <= 2) + (u != t)"}}));
}

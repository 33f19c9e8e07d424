// Fcn: expressions in t and the inputs against closed forms, an integrator fed by sin(t)
// against 1 - cos(t), the engine's numeric partials through it, concurrent runs of one model,
// syntax errors and unknown variables with their position; discontinuous expressions
// integrated across their switches against closed forms, at the default settings.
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

namespace {

// x' = Fcn(expr) of u = sin(t) (or of `input`), from x(0) = 0: the integrator's output.
Result integrate(const std::string& expr, const SimOptions& o, const char* input = "Sine",
                 const Json& fcn_params = Json::object()) {
  Diagram d;
  d.add(input, "src");
  Json p = fcn_params;
  p["expr"] = expr;
  d.add("Fcn", "f", p);
  d.add("Integrator", "x");
  d.connect("src.y", "f.u");
  d.connect("f.y", "x.u");
  return simulate(d, o);
}

SimOptions defaults(double t_end) {
  SimOptions o;
  o.t_end = t_end;
  return o;
}

int crossings_of(const Result& r, const std::string& block) {
  int n = 0;
  for (const auto& e : r.events) n += e.block == block && e.what.rfind("zero crossing", 0) == 0;
  return n;
}

}  // namespace

TEST(Fcn, ATernaryOnTheInputIsNotSteppedOverAtTheDefaultSettings) {
  // x' = sign(sin t): x(10) = pi - pi + pi - (10 - 3 pi) = 4 pi - 10. Without its switch
  // located (zero_crossings = false, max_step unlimited) one step went from 0.84 to 8.40 and
  // x(10) was 8.8496.
  const Result r = integrate("u > 0 ? 1 : -1", defaults(10.0));
  EXPECT_NEAR(r.column("x.y").back(), 4 * M_PI - 10, 1e-9);  // measured 1e-13
  EXPECT_EQ(crossings_of(r, "f"), 4);  // leaving u = 0 at the start, at pi, 2 pi, 3 pi
  for (const auto& e : r.events)
    EXPECT_NEAR(std::remainder(e.t, M_PI), 0.0, 1e-9) << e.what << " at " << e.t;
  // Exactly evaluated and unlimited, the solver steps over switches: the reason for both.
  SimOptions unlimited = defaults(10.0);
  unlimited.max_step = 0;
  const Result stepped =
      integrate("u > 0 ? 1 : -1", unlimited, "Sine", {{"zero_crossings", false}});
  EXPECT_GT(std::fabs(stepped.column("x.y").back() - (4 * M_PI - 10)), 1.0);
  // Exactly evaluated under the automatic max_step (10/50): much closer, not exact.
  const Result limited =
      integrate("u > 0 ? 1 : -1", defaults(10.0), "Sine", {{"zero_crossings", false}});
  EXPECT_LT(std::fabs(limited.column("x.y").back() - (4 * M_PI - 10)), 0.05);
}

TEST(Fcn, EveryDiscontinuousOperatorIntegratesToItsClosedForm) {
  // u = sin(t) on [0, 10], integrals of the expressions in closed form.
  const double T = 10.0, c10 = std::cos(10.0);
  const double abs_sin = 6.0 + (1.0 - std::cos(10.0 - 3 * M_PI));  // 3 arches of 2, then part
  struct Case {
    const char* expr;
    double integral;
  } cases[] = {
      {"abs(u)", abs_sin},
      {"sign(u)", 4 * M_PI - 10},
      {"max(u, 0)", 2.0 + 2.0 + 0.0},  // the positive arches: (0, pi), (2 pi, 3 pi)
      {"min(u, 0, 1)", (1 - c10) - 4.0},
      {"floor(2*u)", 0.0},  // computed below
      {"u >= 0.5 && u < 2 ? 1 : 0", 0.0},
      {"mod(t, 3)", 3 * 4.5 + 0.5},  // three saw teeth of area 4.5, then t - 9 on [9, 10]
      {"rem(-t, 4)", -(2 * 8.0 + 2.0)},
      {"round(t) - fix(t/2) + ceil(t/4)", 0.0},
  };
  // floor(2 sin t), with a = asin(1/2): -pi over [0, 2 pi], pi - 2a over [2 pi, 3 pi], then
  // -1 on (3 pi, 3 pi + a) and -2 up to 10 (< 4 pi - a).
  cases[4].integral = -std::asin(0.5) - 2 * (10 - 3 * M_PI);
  {
    // u >= 0.5 && u < 2: sin t >= 1/2 on [a, pi - a] + 2 pi k: two of them before 10.
    const double a = std::asin(0.5);
    cases[5].integral = 2 * (M_PI - 2 * a);
  }
  {
    // round(t): sum over [0, 10] = 0*0.5 + (1+...+9)*1 + 10*0.5; fix(t/2): 2 per value 0..4;
    // ceil(t/4): 1 on (0, 4], 2 on (4, 8], 3 on (8, 10].
    cases[8].integral = (45.0 + 5.0) - 2 * (0 + 1 + 2 + 3 + 4) + (4 + 8 + 6);
  }
  for (const auto& c : cases) {
    const Result r = integrate(c.expr, tight_options(T, 0.0));
    // The integrator's own global error at rtol 1e-10 (measured at most 3.1e-8, for abs).
    EXPECT_NEAR(r.column("x.y").back(), c.integral, 1e-7) << c.expr;
    EXPECT_GT(crossings_of(r, "f"), 0) << c.expr;
  }
}

TEST(Fcn, ModesFollowAJumpOfTheInput) {
  // A step from -1 to 1 at t = 1 carries u past the comparison without a crossing: the mode is
  // refreshed at the jump, x = max(0, t - 1).
  const Result r = integrate("u > 0", defaults(3.0), "Step",
                             Json::object());  // Step: 0 -> 1 at t = 1 by default
  EXPECT_NEAR(r.column("x.y").back(), 2.0, 1e-9);
}

TEST(Fcn, ModesAreDiscreteStatesNamedByTheirOperators) {
  Diagram d;
  auto& f = d.add("Fcn", "f", {{"expr", "u > 1 ? floor(u) : abs(u)"}});
  EXPECT_EQ(f.num_discrete_states(), 3);
  ASSERT_EQ(f.zero_crossings().size(), 6u);
  EXPECT_EQ(f.zero_crossings()[0].name, "'>' at 2 up");
  EXPECT_EQ(f.zero_crossings()[2].name, "floor at 8 up");
  auto& smooth = d.add("Fcn", "g", {{"expr", "sin(u) * t"}});
  EXPECT_EQ(smooth.num_discrete_states(), 0);
  EXPECT_FALSE(smooth.has_time_events());
  auto& off = d.add("Fcn", "h", {{"expr", "u > 1"}, {"zero_crossings", false}});
  EXPECT_EQ(off.num_discrete_states(), 0);
  EXPECT_TRUE(off.zero_crossings().empty());
}

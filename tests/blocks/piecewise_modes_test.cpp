// The blocks with modes (Saturation, DeadZone, Abs, Sign; their modes are PiecewiseBlock's): for
// each, a sine through the block against the analytic piecewise function with the crossings at
// the analytic times, and an input that is a solver state (the integral of a cosine), whose
// crossings are located to the solver's tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "design/design_test_support.hpp"

using namespace blocksim;
using blocksim::design_test::run_options;

namespace {

const double kPi = std::acos(-1.0);
const double kPhase = 0.5;    // u = sin(t + kPhase): no switching point at t = 0
const double kEnd = 4 * kPi;  // two periods

struct Case {
  const char* type;
  std::function<void(Diagram&)> add;  // adds the block "b"
  double (*f)(double u);              // the analytic piecewise function
  std::vector<double> levels;         // its switching points
};

double saturation(double u) { return std::min(std::max(u, -0.5), 0.7); }
double dead_zone(double u) { return u > 0.5 ? u - 0.5 : (u < -0.25 ? u + 0.25 : 0.0); }
double abs_value(double u) { return std::fabs(u); }
double sign(double u) { return u > 0 ? 1.0 : (u < 0 ? -1.0 : 0.0); }

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"Saturation",
       [](Diagram& d) {
         d.add("Saturation", "b", {{"lower", -0.5}, {"upper", 0.7}});
       },
       saturation,
       {-0.5, 0.7}},
      {"DeadZone",
       [](Diagram& d) {
         d.add("DeadZone", "b", {{"start", -0.25}, {"end", 0.5}});
       },
       dead_zone,
       {-0.25, 0.5}},
      {"Abs", [](Diagram& d) { d.add("Abs", "b"); }, abs_value, {0.0}},
      {"Sign", [](Diagram& d) { d.add("Sign", "b"); }, sign, {0.0}},
  };
  return c;
}

// The times in (0, kEnd] at which sin(t + kPhase) crosses one of the levels, in order.
std::vector<double> crossing_times(const std::vector<double>& levels) {
  std::vector<double> t;
  for (double c : levels)
    for (int n = 0; n < 3; ++n)
      for (double s : {std::asin(c), kPi - std::asin(c)}) {
        const double tc = s + 2 * kPi * n - kPhase;
        if (tc > 0 && tc <= kEnd) t.push_back(tc);
      }
  std::sort(t.begin(), t.end());
  return t;
}

std::vector<double> event_times(const Result& r) {
  std::vector<double> t;
  for (const auto& e : r.events)
    if (e.block == "b") t.push_back(e.t);
  return t;
}

class PiecewiseModes : public ::testing::TestWithParam<int> {
 protected:
  const Case& c() const { return cases()[GetParam()]; }
};

TEST_P(PiecewiseModes, SineAgainstTheAnalyticFunction) {
  Diagram d;
  d.add("Sine", "u", {{"phase", kPhase}});
  c().add(d);
  d.connect("u.y", "b.u");
  const Result r = simulate(d, run_options(kEnd, 0.01, 1e-10, 1e-12));
  // The zero-crossing functions are exact functions of t here (u is no solver state), so the
  // crossings are located to CVODE's root tolerance in t (~1e-13 at these times): within 1e-9.
  const auto expected = crossing_times(c().levels);
  const auto got = event_times(r);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-9) << i;
  // The branch formula is evaluated on the very input, so the output is the analytic function to
  // the last bit or so (tolerance 1e-15).
  const auto y = r.column("b.y");
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_NEAR(y[i], c().f(std::sin(r.t[i] + kPhase)), 1e-15) << "t = " << r.t[i];
}

TEST_P(PiecewiseModes, CrossingsOfAStateAreLocatedToSolverTolerance) {
  // u = x with x' = cos(t + kPhase), x(0) = sin(kPhase): x is the solver's approximation of
  // sin(t + kPhase). A crossing is the root of the zero-crossing function on the solver's x, found
  // to CVODE's root tolerance in t (~1e-13 here): at the logged event instant x is on the level to
  // 1e-10. Its time differs from the analytic one only by the state's own error E (the largest
  // |x - sin| at the logged times) over the slope |cos| >= 0.69 at these levels: within 2 E (plus
  // 1e-10). Tightening the tolerances (rtol = atol = tol) tightens the times.
  double previous_worst = kInfinity;
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    Diagram d;
    d.add("Sine", "c", {{"phase", kPhase + kPi / 2}});
    d.add("Integrator", "x", {{"x0", std::vector<double>{std::sin(kPhase)}}});
    c().add(d);
    d.connect("c.y", "x.u");
    d.connect("x.y", "b.u");
    SimOptions opt = run_options(kEnd, 0.05, tol, tol);
    opt.log_events = true;  // rows just before and after each event
    const Result r = simulate(d, opt);
    const auto x = r.column("x.y"), y = r.column("b.y");
    double state_error = 0;
    for (std::size_t i = 0; i < r.t.size(); ++i)
      state_error = std::max(state_error, std::fabs(x[i] - std::sin(r.t[i] + kPhase)));
    const auto expected = crossing_times(c().levels);
    std::vector<const EventRecord*> got;
    for (const auto& e : r.events)
      if (e.block == "b") got.push_back(&e);
    ASSERT_EQ(got.size(), expected.size()) << "tol = " << tol;
    double worst = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      const double te = got[i]->t;
      EXPECT_NEAR(te, expected[i], 2 * state_error + 1e-10)
          << "tol = " << tol << ", crossing " << i;
      worst = std::max(worst, std::fabs(te - expected[i]));
      const auto row = std::find(r.t.begin(), r.t.end(), te);
      ASSERT_NE(row, r.t.end()) << "the event instant is logged (log_events)";
      const double xe = x[static_cast<std::size_t>(row - r.t.begin())];
      const double level = *std::min_element(
          c().levels.begin(), c().levels.end(),
          [xe](double a, double b) { return std::fabs(xe - a) < std::fabs(xe - b); });
      EXPECT_NEAR(xe, level, 1e-10) << "tol = " << tol << ", crossing " << i;
    }
    EXPECT_LT(worst, previous_worst) << "tol = " << tol;
    previous_worst = worst;
    // Between crossings the mode is the branch of the input: y is f(x) at every logged time but
    // the event instants (where the row before the event still has the old mode).
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      const auto at_event = [&](const EventRecord* e) { return e->t == r.t[i]; };
      if (std::none_of(got.begin(), got.end(), at_event)) {
        EXPECT_NEAR(y[i], c().f(x[i]), 1e-15) << "tol = " << tol << ", t = " << r.t[i];
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Blocks, PiecewiseModes, ::testing::Range(0, 4),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(cases()[p.param].type);
                         });

}  // namespace

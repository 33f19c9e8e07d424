// Newton's linear solver (SimOptions::linear_solver): the Jacobian's band from the model's
// structure, band LU chosen automatically for large narrow-band models:
// - a chain of N first-order lags has the band (upper 0, lower 1) and, solved on it, follows the
//   closed form (the Erlang CDF) to 1e-6;
// - band and dense agree to solver tolerance; small or wide-band models stay dense, models of
//   16 to 63 states take the band when it is under a quarter of the dense matrix;
// - the start evaluates each output a bounded number of times, whatever the model's size.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "dc_motor_model.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// ref -> lag1 -> ... -> lagN, each 1 / (tau s + 1); with feedback, lagN's output is subtracted
// at the input (the band then spans the whole chain).
Diagram lag_chain(int n, double tau, bool feedback = false) {
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  std::string prev = "ref.y";
  if (feedback) {
    d.add("Sum", "err", {{"signs", "+-"}});
    d.connect("ref.y", "err.u1");
    prev = "err.y";
  }
  for (int i = 1; i <= n; ++i) {
    const std::string name = "lag" + std::to_string(i);
    d.add("TransferFunction", name, {{"num", {1.0}}, {"den", {tau, 1.0}}});
    d.connect(prev, name + ".u");
    prev = name + ".y";
  }
  if (feedback) d.connect(prev, "err.u2");
  return d;
}

// The k-th lag's step response: 1 - sum_{j<k} e^-x x^j / j!, x = t / tau (the Erlang CDF).
double erlang(int k, double x) {
  if (x <= 0) return 0;
  double s = 0;
  for (int j = 0; j < k; ++j) s += std::exp(-x + j * std::log(x) - std::lgamma(j + 1.0));
  return 1 - s;
}

SimOptions options(double t_end) { return tight_options(t_end, t_end / 100, 1e-8, 1e-11); }

}  // namespace

TEST(LinearSolver, AChainOfLagsIsSolvedOnItsBandAndFollowsTheClosedForm) {
  const int n = 200;
  const double tau = 0.05;
  SimOptions o = options(10.0);
  o.log = {"lag1.y", "lag50.y", "lag200.y"};
  const Result r = simulate(lag_chain(n, tau), o);
  EXPECT_EQ(r.linear_solver, "band (upper 0, lower 1)");
  for (std::size_t i = 0; i < r.t.size(); i += 10)
    for (int k : {1, 50, 200})
      EXPECT_NEAR(r.at("lag" + std::to_string(k) + ".y", r.t[i]), erlang(k, r.t[i] / tau), 1e-6)
          << "lag " << k << " at t = " << r.t[i];
  // Far fewer right-hand sides than the dense Jacobian's N per evaluation.
  EXPECT_LT(r.stats.rhs_evals, r.stats.steps * 3 + r.stats.jac_evals * 4);
}

TEST(LinearSolver, BandAndDenseAgreeToSolverTolerance) {
  SimOptions o = options(5.0);
  o.log = {"lag80.y"};
  o.linear_solver = LinearSolver::Band;
  const Result band = simulate(lag_chain(80, 0.05), o);
  o.linear_solver = LinearSolver::Dense;
  const Result dense = simulate(lag_chain(80, 0.05), o);
  EXPECT_EQ(dense.linear_solver, "dense");
  const auto a = band.column("lag80.y"), b = dense.column("lag80.y");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-7);
  // Forced on the small stiff DC-motor loop (4 states): still the same solution.
  SimOptions m = options(0.5);
  m.log = {"angle.y"};
  m.linear_solver = LinearSolver::Band;
  const Result mb = simulate(dc_motor::pi_loop(), m);
  m.linear_solver = LinearSolver::Auto;
  const Result md = simulate(dc_motor::pi_loop(), m);
  EXPECT_EQ(md.linear_solver, "dense");  // small: auto keeps dense
  EXPECT_NE(mb.linear_solver.find("band"), std::string::npos);
  for (std::size_t i = 0; i < mb.t.size(); ++i)
    EXPECT_NEAR(mb.column("angle.y")[i], md.column("angle.y")[i], 1e-6);
}

TEST(LinearSolver, AutoTakesTheBandBelow64StatesWhenItIsFarSmallerThanTheDenseMatrix) {
  // 12 lags side by side stay dense (below 16 states); 40 take the band (upper 0, lower 0),
  // and 40 coupled in a ring of feedback (band = the whole matrix) stay dense. Each lag's
  // step response is 1 - e^-t/tau.
  auto side_by_side = [](int n) {
    Diagram d;
    d.add("Step", "ref", {{"time", 0.0}});
    for (int i = 0; i < n; ++i) {
      const std::string name = "lag" + std::to_string(i);
      d.add("TransferFunction", name, {{"num", {1.0}}, {"den", {0.1 + 0.01 * i, 1.0}}});
      d.connect("ref.y", name + ".u");
    }
    return d;
  };
  SimOptions o = options(1.0);
  o.log = {"lag0.y", "lag11.y"};
  EXPECT_EQ(simulate(side_by_side(12), o).linear_solver, "dense");
  const Result r = simulate(side_by_side(40), o);
  EXPECT_EQ(r.linear_solver, "band (upper 0, lower 0)");
  for (std::size_t i = 0; i < r.t.size(); i += 10) {
    EXPECT_NEAR(r.at("lag0.y", r.t[i]), 1 - std::exp(-r.t[i] / 0.1), 1e-6);
    EXPECT_NEAR(r.at("lag11.y", r.t[i]), 1 - std::exp(-r.t[i] / 0.21), 1e-6);
  }
  o.log = {"lag40.y"};
  EXPECT_EQ(simulate(lag_chain(40, 0.05, true), o).linear_solver, "dense");
}

TEST(LinearSolver, AutoChoosesSparseWhenTheBandIsWideButThePatternIsNot) {
  SimOptions o = options(1.0);
  o.log = {"lag100.y"};
  const Result r = simulate(lag_chain(100, 0.05, true), o);  // feedback: lag100 -> lag1
  EXPECT_EQ(r.linear_solver, "sparse (KLU, 200 entries)");   // 2 per row, the corner included
  o.linear_solver = LinearSolver::Band;  // forced: the band is the whole matrix, still right
  const Result b = simulate(lag_chain(100, 0.05, true), o);
  EXPECT_EQ(b.linear_solver, "band (upper 99, lower 1)");
  o.linear_solver = LinearSolver::Dense;
  const Result d = simulate(lag_chain(100, 0.05, true), o);
  ASSERT_EQ(r.t.size(), b.t.size());
  ASSERT_EQ(r.t.size(), d.t.size());
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXPECT_NEAR(r.column("lag100.y")[i], b.column("lag100.y")[i], 1e-7);
    EXPECT_NEAR(r.column("lag100.y")[i], d.column("lag100.y")[i], 1e-7);
  }
  // CVODE's difference quotients cannot fill a sparse matrix: refused, with the way out.
  o.linear_solver = LinearSolver::Sparse;
  o.jacobian = JacobianMethod::DifferenceQuotient;
  try {
    simulate(lag_chain(100, 0.05, true), o);
    ADD_FAILURE() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.param(), "linear_solver");
    EXPECT_NE(std::string(e.what()).find("assembled"), std::string::npos) << e.what();
  }
}

namespace {

// y = u, counting its evaluations.
class CountingPassThrough : public Block {
 public:
  explicit CountingPassThrough(long* count) : count_(count) {
    add_input("u");
    add_output("y");
  }
  void calc_output(const Context& ctx, int, double* y) const override {
    ++*count_;
    y[0] = ctx.in(0);
  }

 private:
  long* count_;
};

// With `modes`, a Saturation after every lag: each sets its mode in initialize().
long evaluations_of_the_first_block(int n, bool modes = false) {
  Diagram d = lag_chain(n, 0.05);
  for (int k = 1; modes && k <= n; ++k) {
    const std::string s = "sat" + std::to_string(k);
    d.add("Saturation", s, {{"lower", -0.5}, {"upper", 0.5}});
    d.connect("lag" + std::to_string(k) + ".y", s + ".u");
  }
  long count = 0;
  d.add_block("probe", std::make_shared<CountingPassThrough>(&count));
  d.connect("ref.y", "probe.u");
  SimOptions o;
  o.t_end = 1e-6;
  o.output_times = {0.0, 1e-6};
  simulate(d, o);
  return count;
}

}  // namespace

// Initialising the blocks re-evaluated every output after each block with states: a start
// quadratic in the size of the model. The work per block now does not grow with the model.
TEST(LinearSolver, TheStartIsLinearInTheSizeOfTheModel) {
  const long small = evaluations_of_the_first_block(50);
  const long large = evaluations_of_the_first_block(400);
  EXPECT_LT(large, small + 20) << "50 lags: " << small << " evaluations, 400 lags: " << large;
  // Blocks that set a mode at the start (a re-evaluation of everything after each made it
  // quadratic again).
  const long small_modes = evaluations_of_the_first_block(50, true);
  const long large_modes = evaluations_of_the_first_block(400, true);
  EXPECT_LT(large_modes, small_modes + 20)
      << "50 saturations: " << small_modes << " evaluations, 400: " << large_modes;
}

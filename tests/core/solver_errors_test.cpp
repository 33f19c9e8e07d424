// Run-time failures: NaN/Inf naming the block, CVODE flags by name, exceptions from blocks, and
// the partial result that every failing run keeps.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// y = log(u): NaN once u < 0.
class Log : public Block {
 public:
  Log() {
    add_input("u");
    add_output("y");
  }
  void calc_output(const Context& ctx, int, double* y) const override {
    y[0] = std::log(ctx.in(0));
  }
};

// dx/dt = sqrt(0.5 - t): NaN for every t past 0.5.
class BlowUp : public Block {
 public:
  BlowUp() {
    add_output("y", 1, Feedthrough::none());
    add_states({0.0});
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.x()[0]; }
  void calc_derivatives(const Context& ctx, double* dx) const override {
    dx[0] = std::sqrt(0.5 - ctx.time());
  }
};

class Throws : public Block {
 public:
  Throws() {
    add_output("y", 1, Feedthrough::none());
    add_states({0.0});
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.x()[0]; }
  void calc_derivatives(const Context& ctx, double* dx) const override {
    if (ctx.time() > 0.25) throw std::runtime_error("sensor model out of range");
    dx[0] = 1.0;
  }
};

Diagram log_of_falling_ramp() {
  // u = 1 - t: log(u) is NaN after t = 1.
  Diagram d;
  d.add("Constant", "minus_one", {{"value", {-1.0}}});
  d.add("Integrator", "u", {{"x0", {1.0}}});
  d.add_block("log", std::make_shared<Log>(), "Log");
  d.connect("minus_one.y", "u.u");
  d.connect("u.y", "log.u");
  return d;
}

}  // namespace

TEST(SolverErrors, NanOutputNamesTheBlockAndKeepsPartialResults) {
  SimOptions opt;
  opt.t_end = 2.0;
  opt.output_step = 0.1;
  try {
    simulate(log_of_falling_ramp(), opt);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("block \"log\" (type Log): output \"y\" is NaN or infinite"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("Hint:"), std::string::npos) << msg;
    ASSERT_TRUE(e.partial_result());
    const Result& r = *e.partial_result();
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.error, msg);
    ASSERT_GE(r.t.size(), 10u);  // t = 0 .. 0.9 at least
    EXPECT_LE(r.t.back(), 1.0);
    EXPECT_NEAR(r.at("log.y", 0.5), std::log(0.5), 1e-6);
  }
}

TEST(SolverErrors, NonFiniteDerivativeNamesTheBlock) {
  Diagram d;
  d.add_block("blow", std::make_shared<BlowUp>(), "BlowUp");
  SimOptions opt;
  opt.t_end = 2.0;
  EXPECT_THROW_MSG(
      simulate(d, opt), SolverError,
      "block \"blow\" (type BlowUp): derivative of state 0 is NaN or infinite at t = 0.5");
}

TEST(SolverErrors, CvodeFlagIsNamed) {
  Diagram d;
  d.add("Constant", "c");
  d.add("Integrator", "i", {{"x0", {1.0}}});
  d.connect("c.y", "i.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.rtol = 1e-20;  // far below machine precision
  opt.atol = 1e-20;
  EXPECT_THROW_MSG(simulate(d, opt), SolverError, "CV_TOO_MUCH_ACC", "loosen rtol/atol");
}

TEST(SolverErrors, ExceptionInBlockDoesNotCrossCvode) {
  Diagram d;
  d.add_block("bad", std::make_shared<Throws>(), "Throws");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.05;
  try {
    simulate(d, opt);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor model out of range"), std::string::npos);
    ASSERT_TRUE(e.partial_result());
    // Everything the solver had accepted before the failing trial at t > 0.25 is kept.
    ASSERT_GE(e.partial_result()->t.size(), 2u);
    EXPECT_LE(e.partial_result()->t.back(), 0.25);
    EXPECT_DOUBLE_EQ(e.partial_result()->at("bad.y", 0.05), 0.05);
  }
}

TEST(SolverErrors, MaxStepsStopsTheRun) {
  Diagram d;
  d.add("Constant", "c");
  d.add("Integrator", "i");
  d.connect("c.y", "i.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.max_step = 1e-3;
  opt.max_steps = 10;
  // max_step 1e-3 over [0, 1] cannot fit in 10 steps: known before the first step.
  EXPECT_THROW_MSG(simulate(d, opt), SolverError,
                   "the max_step setting limits the step to 0.001 s: [0, 1] needs at least "
                   "1000 steps, more than max_steps = 10",
                   "raise max_step or max_steps");
  // A fast input needs many steps, found while running.
  Diagram fast;
  fast.add("Sine", "s", {{"frequency", 1000.0}});
  fast.add("Integrator", "i");
  fast.connect("s.y", "i.u");
  SimOptions o2;
  o2.t_end = 1.0;
  o2.max_step = 0;  // unlimited: "auto" alone would need 50 steps, refused before the first
  o2.max_steps = 10;
  EXPECT_THROW_MSG(simulate(fast, o2), SolverError, "reached max_steps = 10", "raise max_steps");
}

TEST(SolverErrors, VanishingDelayFailsAtOnceNamingTheBlock) {
  Diagram d;
  d.add("Sine", "s");
  d.add("TransportDelay", "delay", {{"delay", 1e-9}});
  d.add("Integrator", "i");
  d.connect("s.y", "delay.u");
  d.connect("delay.y", "i.u");
  SimOptions opt;
  opt.t_end = 1.0;
  EXPECT_THROW_MSG(simulate(d, opt), SolverError,
                   "block \"delay\" (type TransportDelay) limits the step to 1e-9 s",
                   "needs at least 1e9 steps", "a delay this short");
}

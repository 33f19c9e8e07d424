// Runs that must stop: the interrupt callback (Ctrl-C in the CLI and Python), the wall-clock
// budget, the cap on logged rows; and the one check of every simulation setting.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>
#include <thread>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;
using Clock = std::chrono::steady_clock;

namespace {

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// A fast oscillation through a lag, resolved to rtol 1e-10 for 1e4 s: about 1e8 steps, so a
// run only ends by its budget or an interruption.
Diagram endless() {
  Diagram d;
  d.add("Sine", "src", {{"frequency", 1000.0}});
  d.add("TransferFunction", "lag", {{"num", {1.0}}, {"den", {1.0, 1.0}}});
  d.connect("src.y", "lag.u");
  return d;
}

SimOptions endless_options() {
  SimOptions opt;
  opt.t_end = 1e4;  // minutes of wall time
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  opt.output_step = 0.01;  // 1e6 rows
  return opt;
}

// dx/dt = cos(1000 t), and every evaluation busy-waits 200 us: one CVODE call in normal mode
// (up to 500 steps) lasts a tenth of a second or more, so only a poll from inside the
// right-hand side stops such a run within milliseconds.
class Slow : public Block {
 public:
  Slow() {
    add_output("y", 1, Feedthrough::none());
    add_states({0.0});
  }
  void calc_output(const Context& ctx, int, double* y) const override { y[0] = ctx.x()[0]; }
  void calc_derivatives(const Context& ctx, double* dx) const override {
    const auto until = Clock::now() + std::chrono::microseconds(200);
    while (Clock::now() < until) {
    }
    dx[0] = std::cos(1000.0 * ctx.time());
  }
};

// Stops `opt`'s run `after` ms from now (from another thread); returns when it was asked.
struct DelayedStop {
  std::atomic<bool> flag{false};
  std::atomic<long long> asked_ns{0};
  std::thread th;
  DelayedStop(SimOptions& opt, int after_ms) {
    opt.interrupt = [this] { return flag.load(std::memory_order_relaxed); };
    th = std::thread([this, after_ms] {
      std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
      asked_ns = Clock::now().time_since_epoch().count();
      flag = true;
    });
  }
  ~DelayedStop() { th.join(); }
  Clock::time_point asked() const { return Clock::time_point(Clock::duration(asked_ns.load())); }
};

void expect_consistent_partial(const SolverError& e) {
  ASSERT_TRUE(e.partial_result());
  const Result& r = *e.partial_result();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, e.what());
  ASSERT_FALSE(r.t.empty());
  for (const auto& s : r.series)
    EXPECT_EQ(s.data.size(), r.t.size() * static_cast<std::size_t>(s.width)) << s.name;
  EXPECT_LE(r.t.back(), e.time() + 1e-9);
}

}  // namespace

TEST(RunLimits, TimeoutStopsTheRunWithALocatedMessageAndPartialResults) {
  SimOptions opt = endless_options();
  opt.timeout = 0.2;
  const auto t0 = Clock::now();
  try {
    simulate(endless(), opt);
    FAIL() << "expected SolverError";
  } catch (const Interrupted& e) {
    FAIL() << "a timeout is not an interruption: " << e.what();
  } catch (const SolverError& e) {
    const double ms = ms_between(t0, Clock::now());
    EXPECT_GE(ms, 200.0);
    EXPECT_LT(ms, 500.0) << "the budget was overrun";  // margin for a loaded CI machine
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("wall-clock timeout of 0.2 s reached at t = ", 0), 0u) << msg;
    EXPECT_NE(msg.find("Hint: raise \"timeout\""), std::string::npos) << msg;
    EXPECT_GT(e.time(), 0.0);
    expect_consistent_partial(e);
    EXPECT_GE(e.partial_result()->t.size(), 10u);  // 1 ms output grid, well past t = 0.01
    EXPECT_GT(e.partial_result()->stats.steps, 100);
  }
}

TEST(RunLimits, InterruptCallbackStopsWithInterruptedWithinMilliseconds) {
  SimOptions opt = endless_options();
  opt.timeout = 20;  // a safety net: the test fails, never hangs
  DelayedStop stop(opt, 100);
  try {
    simulate(endless(), opt);
    FAIL() << "expected Interrupted";
  } catch (const Interrupted& e) {
    const double ms = ms_between(stop.asked(), Clock::now());
    EXPECT_LT(ms, 50.0) << "stop latency";  // about 2 ms; margin for a loaded CI machine
    std::printf("[ latency  ] interrupt -> Interrupted: %.2f ms\n", ms);
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("interrupted at t = ", 0), 0u) << msg;
    EXPECT_EQ(msg.find("Hint"), std::string::npos) << msg;
    expect_consistent_partial(e);  // how many rows depends on the machine's speed (ASan...)
  }
}

TEST(RunLimits, InterruptIsPolledFromInsideALongSolverCall) {
  Diagram d;
  d.add_block("slow", std::make_shared<Slow>(), "Slow");
  SimOptions opt;
  opt.t_end = 1e6;
  opt.output_step = 1e6;  // one solver call of 500 steps at a time: >= 100 ms each
  opt.rtol = 1e-10;
  opt.timeout = 20;
  DelayedStop stop(opt, 150);
  try {
    simulate(d, opt);
    FAIL() << "expected Interrupted";
  } catch (const Interrupted& e) {
    const double ms = ms_between(stop.asked(), Clock::now());
    // About 0.5 ms; without the poll from the right-hand side it is >= 86 ms.
    EXPECT_LT(ms, 50.0) << "stop latency with a 200 us right-hand side";
    std::printf("[ latency  ] interrupt inside one CVODE call -> Interrupted: %.2f ms\n", ms);
    EXPECT_GT(e.time(), 0.0);
    expect_consistent_partial(e);  // the row at t = 0
  }
}

TEST(RunLimits, TimeoutInsideALongSolverCall) {
  Diagram d;
  d.add_block("slow", std::make_shared<Slow>(), "Slow");
  SimOptions opt;
  opt.t_end = 1e6;
  opt.output_step = 1e6;
  opt.rtol = 1e-10;
  opt.timeout = 0.1;
  const auto t0 = Clock::now();
  EXPECT_THROW_MSG(simulate(d, opt), SolverError, "wall-clock timeout of 0.1 s reached at t = ");
  EXPECT_LT(ms_between(t0, Clock::now()), 150.0);
}

TEST(RunLimits, InterruptBeforeTheFirstStepKeepsTheInitialRow) {
  SimOptions opt = endless_options();
  int calls = 0;
  opt.interrupt = [&] { return ++calls > 0; };
  try {
    simulate(endless(), opt);
    FAIL() << "expected Interrupted";
  } catch (const Interrupted& e) {
    EXPECT_STREQ(e.what(), "interrupted at t = 0");
    EXPECT_EQ(calls, 1);
    ASSERT_TRUE(e.partial_result());
    EXPECT_EQ(e.partial_result()->t.size(), 1u);
  }
}

TEST(RunLimits, AnInterruptCallbackThatSaysNoChangesNothing) {
  Diagram d;
  d.add("Step", "s");
  d.add("TransferFunction", "lag", {{"num", {1.0}}, {"den", {1.0, 1.0}}});
  d.connect("s.y", "lag.u");
  SimOptions opt;
  opt.t_end = 5;
  opt.output_step = 0.01;
  const Result plain = simulate(d, opt);
  long calls = 0;
  opt.interrupt = [&] { return ++calls < 0; };
  opt.timeout = 60;
  const Result watched = simulate(d, opt);
  EXPECT_GT(calls, 0);
  EXPECT_EQ(plain.t, watched.t);
  EXPECT_EQ(plain.get("lag.y").data, watched.get("lag.y").data);
}

TEST(RunLimits, EveryStepLoggingStopsAtMaxSamplesWithPartialResults) {
  SimOptions opt = endless_options();
  opt.output_step = 0;  // every internal step
  opt.max_samples = 500;
  opt.timeout = 20;
  try {
    simulate(endless(), opt);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("logged max_samples = 500 rows at t = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("every internal step is logged"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Hint: raise max_samples"), std::string::npos) << msg;
    expect_consistent_partial(e);
    EXPECT_EQ(e.partial_result()->t.size(), 500u);
  }
  opt.output_times = {0.5};  // a grid plus every step
  opt.log_steps = true;
  EXPECT_THROW_MSG(simulate(endless(), opt), SolverError, "logged max_samples = 500 rows");
}

// --- check_sim_options: one place for every front end ---

TEST(SimOptionsCheck, EveryBadValueNamesItsSetting) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* param;
    std::function<void(SimOptions&)> set;
    const char* fragment;
  };
  const std::vector<Case> cases = {
      {"t_start", [&](SimOptions& o) { o.t_start = nan; }, "must be finite, got nan"},
      {"t_start", [&](SimOptions& o) { o.t_start = -inf; }, "must be finite"},
      {"t_end", [](SimOptions& o) { o.t_end = 0; }, "must be > t_start = 0, got 0"},
      {"t_end", [](SimOptions& o) { o.t_end = -1; }, "> t_start"},
      {"t_end", [&](SimOptions& o) { o.t_end = inf; }, "got inf"},
      {"t_end", [](SimOptions& o) { o.t_start = 20; }, "> t_start = 20, got 10"},
      {"rtol", [](SimOptions& o) { o.rtol = 0; }, "must be in (0, 1), got 0"},
      {"rtol", [](SimOptions& o) { o.rtol = 1; }, "must be in (0, 1), got 1"},
      {"rtol", [](SimOptions& o) { o.rtol = 2; }, "got 2"},
      {"rtol", [](SimOptions& o) { o.rtol = -1e-6; }, "got -1e-6"},
      {"rtol", [&](SimOptions& o) { o.rtol = nan; }, "got nan"},
      {"atol", [](SimOptions& o) { o.atol = -1; }, "must be >= 0, got -1"},
      {"atol", [&](SimOptions& o) { o.atol = inf; }, "got inf"},
      {"atol", [&](SimOptions& o) { o.atol = nan; }, "got nan"},
      {"max_step", [](SimOptions& o) { o.max_step = -2; }, "must be >= 0 or \"auto\", got -2"},
      {"max_step", [&](SimOptions& o) { o.max_step = inf; }, "must be finite, got inf"},
      {"initial_step", [](SimOptions& o) { o.initial_step = -0.1; }, "got -0.1"},
      {"initial_step", [&](SimOptions& o) { o.initial_step = nan; }, "got nan"},
      {"max_steps", [](SimOptions& o) { o.max_steps = 0; }, "must be >= 1, got 0"},
      {"output_step", [](SimOptions& o) { o.output_step = -0.1; }, "got -0.1"},
      {"output_step", [&](SimOptions& o) { o.output_step = inf; }, "got inf"},
      {"output_step", [&](SimOptions& o) { o.output_step = nan; }, "got nan"},
      {"output_times",
       [&](SimOptions& o) {
         o.output_times = {0.1, nan};
       },
       "must be finite"},
      {"output_times", [&](SimOptions& o) { o.output_times = {inf}; }, "got inf"},
      {"max_consecutive_events", [](SimOptions& o) { o.max_consecutive_events = 0; },
       ">= 1, got 0"},
      {"min_event_gap", [](SimOptions& o) { o.min_event_gap = -1; }, ">= 0"},
      {"max_samples", [](SimOptions& o) { o.max_samples = 0; }, "must be >= 1, got 0"},
      {"timeout", [](SimOptions& o) { o.timeout = -1; }, "must be >= 0, got -1"},
      {"timeout", [&](SimOptions& o) { o.timeout = inf; }, "got inf"},
  };
  Diagram d;
  d.add("Constant", "c");
  for (const Case& c : cases) {
    SimOptions o;
    c.set(o);
    try {
      check_sim_options(o);
      ADD_FAILURE() << "accepted a bad " << c.param;
    } catch (const ParamError& e) {
      EXPECT_EQ(e.param(), c.param) << e.what();
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(std::string("simulation: parameter \"") + c.param + "\": ", 0), 0u)
          << msg;
      EXPECT_NE(msg.find(c.fragment), std::string::npos) << msg << "\n  lacks: " << c.fragment;
    }
    EXPECT_THROW(simulate(d, o), ParamError) << c.param;  // simulate() checks the same way
  }
}

TEST(SimOptionsCheck, EdgeValuesAreAccepted) {
  Diagram d;
  d.add("Constant", "c");
  d.add("Integrator", "i", {{"x0", {1.0}}});
  d.connect("c.y", "i.u");
  SimOptions o;
  o.t_end = 1;
  o.atol = 0;  // CVODE accepts a pure relative tolerance (while no state is 0)
  o.rtol = 0.5;
  o.output_step = 0;   // 0: not given (every step)
  o.max_step = 0;      // unlimited
  o.initial_step = 0;  // automatic
  o.timeout = 0;       // none
  EXPECT_NO_THROW(check_sim_options(o));
  EXPECT_TRUE(simulate(d, o).ok);
  Diagram zero;  // a state at exactly 0: CVODE's error weight 1 / (rtol |x|) is infinite
  zero.add("Constant", "c");
  zero.add("Integrator", "i");
  zero.connect("c.y", "i.u");
  EXPECT_THROW_MSG(simulate(zero, o), SolverError, "CV_ILL_INPUT",
                   "Hint: atol = 0 needs every state to stay nonzero");
  o = SimOptions{};
  o.t_start = -2;
  o.t_end = -1;
  o.output_step = 0.25;
  o.max_samples = 5;  // exactly the grid's 5 rows
  const Result r = simulate(d, o);
  EXPECT_EQ(r.t.size(), 5u);
  o.max_samples = 4;
  EXPECT_THROW_MSG(simulate(d, o), ParamError,
                   "parameter \"output_step\": 0.25 over [-2, -1] gives 5 samples, more than "
                   "max_samples = 4");
}

TEST(SimOptionsCheck, SampleCountsAreComputedWithoutOverflow) {
  SimOptions o;
  o.t_end = 10;
  o.output_step = 1e-12;
  EXPECT_NEAR(output_sample_count(o), 1e13, 100);
  EXPECT_THROW_MSG(check_sim_options(o), ParamError,
                   "simulation: parameter \"output_step\": 1e-12 over [0, 10] gives 1e13 samples, "
                   "more than max_samples = 1e7. Hint: raise max_samples or output_step");
  o.output_step = 1e-320;  // subnormal: 10 / 1e-320 is infinite
  EXPECT_TRUE(std::isinf(output_sample_count(o)));
  EXPECT_THROW_MSG(check_sim_options(o), ParamError, "gives inf samples");
  o.t_start = -1e300;
  o.t_end = 1e300;
  o.output_step = 1e-300;
  EXPECT_THROW_MSG(check_sim_options(o), ParamError, "samples, more than max_samples");
  o = SimOptions{};
  o.t_end = 1;
  o.output_step = 0.1;
  EXPECT_DOUBLE_EQ(output_sample_count(o), 11);
  o.output_step = 0.3;  // 0, 0.3, 0.6, 0.9 and t_end
  EXPECT_DOUBLE_EQ(output_sample_count(o), 5);
  o.output_times = {0.5, 0.25, 0.75};
  EXPECT_DOUBLE_EQ(output_sample_count(o), 3);
  o.max_samples = 2;
  EXPECT_THROW_MSG(check_sim_options(o), ParamError,
                   "parameter \"output_times\": 3 times, more than max_samples = 2",
                   "give fewer times");
  o = SimOptions{};
  EXPECT_DOUBLE_EQ(output_sample_count(o), 0);  // every step: capped while running
}

// --- nothing escapes simulate() unlocated ---

class NoMemoryForWork : public Block {
 public:
  NoMemoryForWork() { add_output("y"); }
  void calc_output(const Context&, int, double* y) const override { y[0] = 0; }
  std::unique_ptr<Work> make_work() const override { throw std::bad_alloc(); }
};

class ThrowsLengthError : public Block {
 public:
  ThrowsLengthError() { add_output("y"); }
  void calc_output(const Context& ctx, int, double* y) const override {
    if (ctx.time() > 0.5) throw std::length_error("vector::reserve");
    y[0] = ctx.time();
  }
};

class ThrowsInHandler : public Block {
 public:
  ThrowsInHandler() { add_output("y"); }
  void calc_output(const Context&, int, double* y) const override { y[0] = 0; }
  double next_time_event(const Context&) const override { return 0.3; }
  void on_time_event(EventContext&) const override { throw std::runtime_error("no table"); }
};

TEST(RunLimits, OutOfMemoryPreparingTheRunIsASolverError) {
  Diagram d;
  d.add_block("hog", std::make_shared<NoMemoryForWork>(), "Hog");
  SimOptions o;
  try {
    simulate(d, o);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("out of memory while preparing the run's buffers", 0), 0u) << msg;
    EXPECT_NE(msg.find("Hint: log fewer signals"), std::string::npos) << msg;
    ASSERT_TRUE(e.partial_result());
    EXPECT_FALSE(e.partial_result()->ok);
    EXPECT_TRUE(e.partial_result()->t.empty());
  }
}

TEST(RunLimits, StandardExceptionsFromBlocksNameTheBlock) {
  Diagram d;
  d.add_block("len", std::make_shared<ThrowsLengthError>(), "Len");
  SimOptions o;
  o.t_end = 1;
  o.output_step = 0.1;
  EXPECT_THROW_MSG(simulate(d, o), SolverError,
                   "block \"len\" (type Len): vector::reserve (at t = ");
  Diagram h;
  h.add_block("table", std::make_shared<ThrowsInHandler>(), "Table");
  try {
    simulate(h, o);
    FAIL() << "expected SolverError";
  } catch (const SolverError& e) {
    EXPECT_STREQ(e.what(), "block \"table\" (type Table): no table (at t = 0.3)");
    ASSERT_TRUE(e.partial_result());
    EXPECT_EQ(e.partial_result()->t.size(), 3u);  // 0, 0.1, 0.2
  }
}

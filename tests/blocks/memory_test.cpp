// Memory: the input at the previous accepted step, checked against the run's own accepted
// points (every-step logging): y(t_k) = u(t_k-1), the initial value at the start, grid rows
// inside a step, vectors and the post-event input after a Step's event; a loop closed only
// through the Memory (compiles with algebraic_loops = error and counts the steps); a snapshot
// continuation that carries the stored input over; linearisation refused; parameter errors.
#include "blocksim/blocks/memory.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "blocksim/diagram.hpp"
#include "blocksim/linearize.hpp"
#include "blocksim/model.hpp"
#include "blocksim/simulator.hpp"
#include "blocksim/snapshot.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

// mem.u = [clock, step(0.5)]; an oscillator beside it makes CVODE take many uneven steps.
Diagram clock_and_step_into_memory(double initial) {
  Diagram d;
  d.add("Clock", "clk");
  d.add("Step", "st", {{"time", 0.5}, {"initial", 0.0}, {"final", 1.0}});
  d.add("Mux", "mx", {{"widths", {1.0, 1.0}}});
  d.add("Memory", "mem", {{"initial", initial}, {"width", 2}});
  d.add("Integrator", "x", {{"x0", {1.0, 0.0}}});
  d.add("Gain", "A", {{"k", {{0.0, 1.0}, {-40.0, -0.3}}}});
  d.connect("clk.y", "mx.u1");
  d.connect("st.y", "mx.u2");
  d.connect("mx.y", "mem.u");
  d.connect("x.y", "A.u");
  d.connect("A.y", "x.u");
  return d;
}

// The distinct logged times of an every-step run: the engine's accepted points.
std::vector<double> accepted_points(const Result& r) {
  std::vector<double> t = r.t;
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

// What Memory must show at time tq: u(t_k+) at the latest accepted point t_k < tq, with
// u = [t, step(t)] (the step's post-event value at 0.5 is 1), or `initial` at and before t_0.
std::pair<double, double> expected(const std::vector<double>& points, double tq, double initial) {
  const auto it = std::lower_bound(points.begin(), points.end(), tq);  // first point >= tq
  if (it == points.begin()) return {initial, initial};
  const double tk = *(it - 1);
  return {tk, tk >= 0.5 ? 1.0 : 0.0};
}

}  // namespace

TEST(Memory, OutputIsTheInputAtThePreviousAcceptedStep) {
  SimOptions o;
  o.t_end = 1.0;
  o.log_events = true;  // both rows at the step's instant
  const Result r = simulate(clock_and_step_into_memory(-3.0), o);
  const std::vector<double> points = accepted_points(r);
  ASSERT_GT(points.size(), 30u);
  ASSERT_TRUE(std::binary_search(points.begin(), points.end(), 0.5));
  const auto clock = r.column("mem.y", 0), step = r.column("mem.y", 1);
  EXPECT_EQ(clock[0], -3.0);
  EXPECT_EQ(step[0], -3.0);
  int after_event = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const auto [c, s] = expected(points, r.t[i], -3.0);
    EXPECT_EQ(clock[i], c) << "row " << i << ", t = " << r.t[i];
    EXPECT_EQ(step[i], s) << "row " << i << ", t = " << r.t[i];
    if (r.t[i] > 0.5 && c == 0.5) ++after_event;
  }
  EXPECT_EQ(after_event, 1);  // the step after the event shows the post-event input, 1
}

TEST(Memory, GridRowsInsideAStepShowTheInputAtItsStart) {
  // The hook makes the engine step one internal step at a time, so the grid does not change the
  // steps: the every-step run's points are this run's too.
  SimOptions steps;
  steps.t_end = 1.0;
  const std::vector<double> points =
      accepted_points(simulate(clock_and_step_into_memory(2.0), steps));
  SimOptions grid = steps;
  grid.output_step = 0.01;
  const Result r = simulate(clock_and_step_into_memory(2.0), grid);
  ASSERT_EQ(r.t.size(), 101u);
  const auto clock = r.column("mem.y", 0), step = r.column("mem.y", 1);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const auto [c, s] = expected(points, r.t[i], 2.0);
    EXPECT_EQ(clock[i], c) << "t = " << r.t[i];
    EXPECT_EQ(step[i], s) << "t = " << r.t[i];
  }
}

TEST(Memory, BreaksAnAlgebraicLoop) {
  // u = 1 + y, y(t_k) = u(t_k-1), y(t_0) = 0: y(t_k) = k, the count of accepted points.
  auto loop = [](const std::string& type) {
    Diagram d;
    d.add("Constant", "one");
    d.add("Sum", "u");
    d.add(type, "m");
    d.connect("one.y", "u.u1");
    d.connect("m.y", "u.u2");
    d.connect("u.y", "m.u");
    return d;
  };
  EXPECT_THROW_MSG(Model{loop("Gain")}, DiagramError, "algebraic loop");
  SimOptions o;  // algebraic_loops = error (the default)
  o.t_end = 10.0;
  o.max_step = 0.5;  // without states CVODE's steps grow fast: at least 20 of them
  const Result r = simulate(loop("Memory"), o);
  const auto y = r.column("m.y");
  ASSERT_GE(r.t.size(), 21u);
  for (std::size_t i = 0; i < r.t.size(); ++i)
    EXPECT_EQ(y[i], static_cast<double>(i)) << "t = " << r.t[i];
}

TEST(Memory, SnapshotContinuationCarriesTheStoredInput) {
  const Diagram d = clock_and_step_into_memory(-3.0);
  SimOptions a;
  a.t_end = 0.73;
  const Result first = simulate(d, a);
  SimOptions b = a;
  b.t_start = 0.73;
  b.t_end = 1.0;
  b.initial_state = first.final_state;
  const Result second = simulate(d, b);
  const auto y1 = first.column("mem.y"), y2 = second.column("mem.y");
  ASSERT_GT(second.t.size(), 2u);
  EXPECT_EQ(second.t[0], 0.73);
  EXPECT_EQ(y2[0], y1.back());  // the output held at t1: u at the first run's last-but-one point
  EXPECT_EQ(y2[1], 0.73);       // then u(t1), stored by the first run
  for (std::size_t i = 1; i < second.t.size(); ++i) EXPECT_EQ(y2[i], second.t[i - 1]);
  EXPECT_EQ(second.column("mem.y", 1)[1], 1.0);

  Snapshot bad = *first.final_state;  // a work of another width is refused, naming the block
  for (BlockSnapshot& s : bad.blocks)
    if (s.type == "Memory") s.work.pop_back();
  b.initial_state = std::make_shared<Snapshot>(bad);
  EXPECT_THROW_MSG(simulate(d, b), DiagramError, "mem", "work data");
}

TEST(Memory, LinearisationIsRefused) {
  const Model m(clock_and_step_into_memory(0.0));
  SimOptions o;
  o.t_end = 0.1;
  EXPECT_THROW_MSG(linearize(m, {"mx.y"}, {"x.y"}, o), DiagramError, "mem", "history");
}

TEST(Memory, ParameterErrors) {
  auto build = [] {
    Diagram d;
    d.add("Memory", "m", {{"width", 0}});
    Model m(d);
  };
  EXPECT_THROW_MSG(build(), Error, "width", "must be in [1, 1e6], got 0");
}

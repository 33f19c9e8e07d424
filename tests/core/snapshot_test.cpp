// Snapshots and warm restarts (blocksim/snapshot.hpp): continuing the paper's E1, E3 (the load
// disturbance after t1) and E4 (the delay's history across t1) from a snapshot gives the
// uninterrupted run (bitwise when both restart the solver at t1); files round-trip exactly;
// snapshots of other diagrams, bad files and bad x0 overrides are refused with clear messages.
#include "blocksim/snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "blocksim/diagram.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

DiagramFile paper(const std::string& name) {
  return load_diagram_file(std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/paper/" + name);
}

// The same absolute output times for every segment (a grid counted from another start would
// round differently).
std::vector<double> grid(double t0, double t1, double dt) {
  std::vector<double> t;
  for (long k = 0; t0 + k * dt <= t1 + 1e-12; ++k) t.push_back(t0 + k * dt);
  return t;
}

struct Split {
  Result whole, first, second;
};

// The whole run, and the same run in two parts joined by a snapshot at t1.
Split split_at(const DiagramFile& f, double t1, double t_end, double dt) {
  SimOptions o = f.options;
  o.t_end = t_end;
  o.output_step = 0;
  o.output_times = grid(0, t_end, dt);
  Split s{simulate(*f.model, o), {}, {}};
  SimOptions a = o;
  a.t_end = t1;
  s.first = simulate(*f.model, a);
  SimOptions b = o;
  b.t_start = t1;
  b.initial_state = s.first.final_state;
  s.second = simulate(*f.model, b);
  return s;
}

// Largest difference of every logged signal between the continuation and the whole run over
// the continuation's rows, relative to the signal's range.
double continuation_error(const Split& s) {
  double worst = 0.0;
  const std::size_t offset = s.whole.t.size() - s.second.t.size();
  for (const Series& ser : s.second.series) {
    const Series& ref = s.whole.get(ser.name);
    double range = 1e-300;
    for (double v : ref.data) range = std::max(range, std::fabs(v));
    for (std::size_t i = 0; i < ser.data.size(); ++i)
      worst = std::max(worst, std::fabs(ser.data[i] - ref.data[offset * ser.width + i]) / range);
  }
  EXPECT_EQ(s.whole.t[offset], s.second.t[0]);
  return worst;
}

bool bitwise_equal(const Split& s) {
  const std::size_t offset = s.whole.t.size() - s.second.t.size();
  for (const Series& ser : s.second.series) {
    const Series& ref = s.whole.get(ser.name);
    for (std::size_t i = 0; i < ser.data.size(); ++i)
      if (ser.data[i] != ref.data[offset * ser.width + i]) {
        ADD_FAILURE() << ser.name << " row " << i / ser.width
                      << " (t = " << s.second.t[i / ser.width] << "): " << ser.data[i]
                      << " continued, " << ref.data[offset * ser.width + i] << " whole";
        return false;
      }
  }
  return true;
}

}  // namespace

TEST(Snapshot, E1ContinuesTheUninterruptedRun) {
  const Split s = split_at(paper("e1_pid.json"), 0.05, 0.3, 0.001);
  ASSERT_TRUE(s.first.final_state);
  EXPECT_EQ(s.first.final_state->t, 0.05);
  EXPECT_LT(continuation_error(s), 1e-6);  // rtol 1e-8: the restart changes the step sequence
}

TEST(Snapshot, E3WithTheLoadDisturbanceAfterTheSnapshot) {
  const Split s = split_at(paper("e3_pid.json"), 3.0, 8.0, 0.001);
  EXPECT_LT(continuation_error(s), 1e-6);
  // The disturbance (onset 5 s) acts in the continuation: the pressure dips after it.
  const Result& r = s.second;
  EXPECT_LT(r.at("pressure.y", 5.5), r.at("pressure.y", 4.9) - 0.1);
}

TEST(Snapshot, BitwiseWhereBothRunsRestartTheSolver) {
  // The load disturbance's onset (t = 5) restarts the solver in the whole run; a snapshot
  // taken there gives a continuation identical to the last bit.
  const Split s = split_at(paper("e3_pid.json"), 5.0, 7.0, 0.001);
  EXPECT_TRUE(bitwise_equal(s));
}

TEST(Snapshot, E4CarriesTheDelayHistoryAcrossTheSnapshot) {
  // t1 = 0.5 s: the delayed input over [0.3, 0.5] comes from the snapshot's history.
  const Split s = split_at(paper("e4_pid.json"), 0.5, 3.0, 0.001);
  EXPECT_LT(continuation_error(s), 1e-6);
  const auto& blocks = s.first.final_state->blocks;
  const auto delay = std::find_if(blocks.begin(), blocks.end(),
                                  [](const BlockSnapshot& b) { return b.path == "delay"; });
  ASSERT_NE(delay, blocks.end());
  EXPECT_TRUE(delay->has_work);
  EXPECT_GT(delay->work.size(), 20u);  // the recorded points over the last 0.2 s
}

TEST(Snapshot, AFileRoundTripsExactly) {
  const DiagramFile f = paper("e4_pid.json");
  SimOptions a = f.options;
  a.t_end = 0.5;
  const Result first = simulate(*f.model, a);
  const std::string path = testing::TempDir() + "/e4_state.json";
  save_snapshot(*first.final_state, path);
  const auto loaded = std::make_shared<Snapshot>(load_snapshot(path));
  EXPECT_EQ(loaded->fingerprint, first.final_state->fingerprint);
  SimOptions b = f.options;
  b.t_start = 0.5;
  b.t_end = 1.0;
  b.initial_state = first.final_state;
  const Result from_memory = simulate(*f.model, b);
  b.initial_state = loaded;
  const Result from_file = simulate(*f.model, b);
  EXPECT_EQ(from_memory.get("pressure.y").data, from_file.get("pressure.y").data);
}

TEST(Snapshot, ADifferentDiagramIsRefusedNamingTheDifference) {
  const DiagramFile e3 = paper("e3_pid.json"), e2 = paper("e2_pid.json");
  SimOptions a = e3.options;
  a.t_end = 1.0;
  const Result r = simulate(*e3.model, a);
  SimOptions b = e2.options;
  b.t_start = 1.0;
  b.t_end = 2.0;
  b.initial_state = r.final_state;
  EXPECT_THROW_MSG(simulate(*e2.model, b), DiagramError, "does not fit this diagram", "load");
  b = e3.options;
  b.t_end = 2.0;  // t_start left at 0
  b.initial_state = r.final_state;
  EXPECT_THROW_MSG(simulate(*e3.model, b), ParamError, "t_start", "taken at t = 1");
}

TEST(Snapshot, ParametersMayChangeTheStructureMayNot) {
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}, {"final", 1.0}});
  d.add("Gain", "k", {{"k", 1.0}});
  d.add("TransferFunction", "lag",
        {{"num", std::vector<double>{1.0}}, {"den", std::vector<double>{1.0, 1.0}}});
  d.connect("ref.y", "k.u");
  d.connect("k.y", "lag.u");
  SimOptions o;
  o.t_end = 1.0;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  const Result r = simulate(d, o);
  Diagram retuned = d;
  retuned.set_params("k", {{"k", 2.0}});
  o.t_start = 1.0;
  o.t_end = 2.0;
  o.initial_state = r.final_state;
  const Result c = simulate(retuned, o);
  // y(1) = 1 - e^-1, then y -> 2 with time constant 1.
  const double y1 = 1 - std::exp(-1.0);
  EXPECT_NEAR(c.at("lag.y", 2.0), 2 + (y1 - 2) * std::exp(-1.0), 1e-8);
  Diagram other = d;
  other.add("Gain", "extra", {{"k", 2.0}});
  other.connect("lag.y", "extra.u");
  EXPECT_THROW_MSG(simulate(other, o), DiagramError, "4 blocks, the snapshot 3",
                   "\"extra\" is new");
}

TEST(Snapshot, X0OverridesSetStatesByBlockName) {
  Diagram d;
  d.add("Constant", "zero", {{"value", 0.0}});
  d.add("Integrator", "acc", {});
  d.connect("zero.y", "acc.u");
  SimOptions o;
  o.t_end = 1.0;
  o.x0 = {{"acc", {2.5}}};
  EXPECT_DOUBLE_EQ(simulate(d, o).at("acc.y", 1.0), 2.5);
  o.x0 = {{"ac", {1.0}}};
  EXPECT_THROW_MSG(simulate(d, o), ParamError, "no block \"ac\"", "acc");
  o.x0 = {{"acc", {1.0, 2.0}}};
  EXPECT_THROW_MSG(simulate(d, o), ParamError, "1 states, got 2 values");
  o.x0 = {{"zero", {1.0}}};
  EXPECT_THROW_MSG(simulate(d, o), ParamError, "has no continuous states");
}

TEST(Snapshot, BadFilesGetClearErrors) {
  const std::string dir = testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  EXPECT_THROW_MSG(load_snapshot(write("a.json", "[1, 2")), DiagramError, "a.json:1:");
  EXPECT_THROW_MSG(load_snapshot(write("b.json", R"({"format": "x"})")), DiagramError, "/format",
                   "not a blocksim snapshot");
  EXPECT_THROW_MSG(
      load_snapshot(write("c.json", R"({"format": "blocksim-snapshot", "version": 1, "t": 0,
        "fingerprint": "0", "blocks": [{"path": "a", "type": "Gain", "x": ["one"], "xd": [],
        "work": null, "clocks": []}]})")),
      DiagramError, "/blocks/0/x/0", "expected a number");
  EXPECT_THROW_MSG(load_snapshot(dir), DiagramError, "is a folder, not a regular file");
  EXPECT_THROW_MSG(load_snapshot(write("d.json", std::string(100, ' ')), 10), DiagramError,
                   "more than the limit");

  // A snapshot whose delay history was tampered with is refused before the run.
  const DiagramFile f = paper("e4_pid.json");
  SimOptions a = f.options;
  a.t_end = 0.3;
  auto snap = std::make_shared<Snapshot>(*simulate(*f.model, a).final_state);
  for (auto& b : snap->blocks)
    if (b.path == "delay") b.work.resize(b.work.size() - 1);
  a.t_start = 0.3;
  a.t_end = 0.6;
  a.initial_state = snap;
  EXPECT_THROW_MSG(simulate(*f.model, a), DiagramError, "block \"delay\"", "work data");
}

TEST(Snapshot, AnInterruptedRunCanBeContinued) {
  const DiagramFile f = paper("e1_pid.json");
  SimOptions o = f.options;
  o.t_end = 0.3;
  o.output_step = 0;
  o.output_times = grid(0, 0.3, 0.001);
  const Result whole = simulate(*f.model, o);
  SimOptions stop = o;
  double reached = 0.0;  // by simulated time, not by polls: the same in any build
  stop.progress = [&](double t) { reached = t; };
  stop.interrupt = [&] { return reached > 0.1; };
  std::shared_ptr<const Snapshot> state;
  try {
    simulate(*f.model, stop);
    FAIL() << "not interrupted";
  } catch (const Interrupted& e) {
    state = e.partial_result()->final_state;
  }
  ASSERT_TRUE(state);
  ASSERT_GT(state->t, 0.1);
  ASSERT_LT(state->t, 0.3);
  SimOptions rest = o;
  rest.t_start = state->t;
  rest.initial_state = state;
  rest.output_times.erase(std::remove_if(rest.output_times.begin(), rest.output_times.end(),
                                         [&](double t) { return t < state->t; }),
                          rest.output_times.end());
  const Result cont = simulate(*f.model, rest);
  EXPECT_NEAR(cont.at("motor.y", 0.3), whole.at("motor.y", 0.3),
              1e-6 * std::fabs(whole.at("motor.y", 0.3)));
}

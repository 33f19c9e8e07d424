// Recorder: y = u, logged alone by name as "rec.y" or "rec".
#include "blocksim/blocks/recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Recorder, LogsItsInputUnderItsOwnName) {
  Diagram d;
  d.add("Sine", "src", {{"frequency", 2.0}});
  d.add("Recorder", "rec");
  d.connect("src.y", "rec.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 0.1;
  opt.log = {"rec.y"};
  const Result r = simulate(d, opt);
  ASSERT_EQ(r.series.size(), 1u);
  EXPECT_EQ(r.series[0].name, "rec.y");
  const auto y = r.column("rec.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) EXPECT_EQ(y[i], std::sin(2.0 * r.t[i]));
}

TEST(Recorder, WideSignalLoggedByBlockName) {
  Diagram d;
  d.add("Constant", "c", {{"value", {1.0, 2.0, 3.0}}});
  d.add("Recorder", "probe", {{"width", 3}});
  d.connect("c.y", "probe.u");
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 1.0;
  opt.log = {"probe"};
  const Result r = simulate(d, opt);
  ASSERT_EQ(r.series.size(), 1u);
  EXPECT_EQ(r.get("probe.y").width, 3);
  EXPECT_EQ(r.get("probe.y").data, (std::vector<double>{1, 2, 3, 1, 2, 3}));
}

TEST(Recorder, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Recorder", "rec", {{"width", 0}}), ParamError,
                   "block \"rec\" (type Recorder)",
                   "parameter \"width\": must be in [1, 1e6], got 0");
  Recorder::Params p;
  p.width = 0;
  EXPECT_THROW_MSG(Recorder{p}, ParamError, "parameter \"width\": must be in [1, 1e6], got 0");
}

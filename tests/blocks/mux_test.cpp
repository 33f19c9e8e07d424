// Mux: concatenation in port order, port widths from `widths`, and parameter errors.
#include "blocksim/blocks/mux.hpp"

#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Mux, ConcatenatesInPortOrder) {
  Diagram d;
  d.add("Constant", "a", {{"value", {1.0}}});
  d.add("Constant", "b", {{"value", {2.0, 3.0, 4.0}}});
  d.add("Ramp", "c");
  const Block& m = d.add("Mux", "m", {{"widths", {1, 3, 1}}});
  d.connect("a.y", "m.u1");
  d.connect("b.y", "m.u2");
  d.connect("c.y", "m.u3");
  ASSERT_EQ(m.inputs().size(), 3u);
  EXPECT_EQ(m.inputs()[1].width, 3);
  EXPECT_EQ(m.outputs()[0].width, 5);
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 1.0;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.get("m.y").data, (std::vector<double>{1, 2, 3, 4, 0, 1, 2, 3, 4, 1}));
}

TEST(Mux, WidthMismatchIsCaughtAtConnect) {
  Diagram d;
  d.add("Constant", "b", {{"value", {2.0, 3.0}}});
  d.add("Mux", "m");
  EXPECT_THROW(d.connect("b.y", "m.u1"), DiagramError);
}

TEST(Mux, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Mux", "m", {{"widths", {1.0, 0.0}}}), ParamError,
                   "block \"m\" (type Mux)", "parameter \"widths[1]\": must be in [1, 1e6], got 0");
  EXPECT_THROW_MSG(d.add("Mux", "m", {{"widths", {1.5}}}), ParamError,
                   "parameter \"widths\": widths[0] must be a whole number in [1, 1e+06], got 1.5");
  EXPECT_THROW_MSG(d.add("Mux", "m", {{"widths", Json::array()}}), ParamError,
                   "parameter \"widths\": must have at least one element");
  EXPECT_THROW_MSG(d.add("Mux", "m", {{"widths", {1e6, 1.0}}}), ParamError,
                   "parameter \"widths\": the total width must be at most 1e+06, got 1000001");
  EXPECT_THROW_MSG(d.add("Mux", "m", {{"widths", std::vector<double>(1025, 1.0)}}), ParamError,
                   "parameter \"widths\": at most 1024 ports");
  Mux::Params p;
  p.widths = {2.0, -1.0};
  EXPECT_THROW_MSG(Mux{p}, ParamError,
                   "parameter \"widths\": widths[1] must be a whole number in [1, 1e+06], got -1");
}

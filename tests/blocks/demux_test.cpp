// Demux: splitting in port order, a Mux -> Demux round trip, per-port feedthrough, errors.
#include "blocksim/blocks/demux.hpp"

#include <gtest/gtest.h>

#include "blocksim/diagram.hpp"
#include "blocksim/simulator.hpp"
#include "test_support.hpp"

using namespace blocksim;

TEST(Demux, SplitsInPortOrder) {
  Diagram d;
  d.add("Constant", "v", {{"value", {1.0, 2.0, 3.0, 4.0}}});
  const Block& s = d.add("Demux", "s", {{"widths", {1, 2, 1}}});
  d.connect("v.y", "s.u");
  ASSERT_EQ(s.outputs().size(), 3u);
  EXPECT_EQ(s.inputs()[0].width, 4);
  EXPECT_EQ(s.outputs()[1].name, "y2");
  EXPECT_EQ(s.outputs()[1].width, 2);
  SimOptions opt;
  opt.t_end = 1.0;
  opt.output_step = 1.0;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.get("s.y1").data, (std::vector<double>{1, 1}));
  EXPECT_EQ(r.get("s.y2").data, (std::vector<double>{2, 3, 2, 3}));
  EXPECT_EQ(r.get("s.y3").data, (std::vector<double>{4, 4}));
}

TEST(Demux, RoundTripThroughMux) {
  Diagram d;
  d.add("Sine", "a");
  d.add("Ramp", "b");
  d.add("Mux", "m");
  d.add("Demux", "s");
  d.connect("a.y", "m.u1");
  d.connect("b.y", "m.u2");
  d.connect("m.y", "s.u");
  SimOptions opt;
  opt.t_end = 2.0;
  opt.output_step = 0.1;
  const Result r = simulate(d, opt);
  EXPECT_EQ(r.column("s.y1"), r.column("a.y"));
  EXPECT_EQ(r.column("s.y2"), r.column("b.y"));
}

TEST(Demux, ParameterErrors) {
  Diagram d;
  EXPECT_THROW_MSG(d.add("Demux", "s", {{"widths", {2.0, 0.5}}}), ParamError,
                   "block \"s\" (type Demux)",
                   "parameter \"widths[1]\": must be in [1, 1e6], got 0.5");
  EXPECT_THROW_MSG(d.add("Demux", "s", {{"widths", {2.5}}}), ParamError,
                   "parameter \"widths\": widths[0] must be a whole number in [1, 1e+06], got 2.5");
  Demux::Params p;
  p.widths = {};
  EXPECT_THROW_MSG(Demux{p}, ParamError, "parameter \"widths\": must have at least one element");
}

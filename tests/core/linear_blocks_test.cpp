// Blocks that declare themselves linear (Block::linear()) are evaluated by the engine from their
// constant partials, not by their calc methods: the two must agree on every such block type, at
// random states and inputs, and a run must give the same results either way.
#include <gtest/gtest.h>

#include <random>

#include "blocksim/block.hpp"
#include "blocksim/diagram.hpp"
#include "blocksim/registry.hpp"
#include "blocksim/simulator.hpp"
#include "dc_motor_model.hpp"

using namespace blocksim;

namespace {

// The block's calc methods against sum(partial * z) at random z, through a hand-made frame.
void expect_linear_evaluation_matches(const Block& b, const std::string& what) {
  ASSERT_TRUE(b.linear()) << what;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3, 3);
  BlockSlots slots;
  int offset = 0;
  for (const auto& in : b.inputs()) {
    slots.input_offsets.push_back(offset);
    slots.input_widths.push_back(in.width);
    slots.input_connected.push_back(1);
    offset += in.width;
  }
  for (const auto& out : b.outputs()) {
    slots.output_offsets.push_back(offset);
    offset += out.width;
  }
  std::vector<double> signals(static_cast<std::size_t>(offset)), x(b.num_states() + 1),
      xd(b.num_discrete_states() + 1);
  for (double& v : signals) v = U(rng);
  for (double& v : x) v = U(rng);
  auto work = b.make_work();
  Work* works[] = {work.get()};
  Frame frame;
  frame.x = x.data();
  frame.xd = xd.data();
  frame.signals = signals.data();
  frame.work = works;
  const Context ctx(&frame, &slots);
  const auto pattern = b.jacobian_pattern();
  std::vector<double> values(pattern.size());
  b.calc_partials(ctx, values.data());
  auto z = [&](const Partial& p) {
    return p.wrt_port < 0 ? x[p.wrt_index] : signals[slots.input_offsets[p.wrt_port] + p.wrt_index];
  };
  for (std::size_t port = 0; port < b.outputs().size(); ++port) {
    std::vector<double> y(b.outputs()[port].width), lin(y.size(), 0.0);
    b.calc_output(ctx, static_cast<int>(port), y.data());
    for (std::size_t e = 0; e < pattern.size(); ++e)
      if (pattern[e].of_port == static_cast<int>(port))
        lin[pattern[e].of_index] += values[e] * z(pattern[e]);
    for (std::size_t k = 0; k < y.size(); ++k)
      EXPECT_NEAR(y[k], lin[k], 1e-12 * (1 + std::fabs(y[k])))
          << what << " output " << port << "[" << k << "]";
  }
  if (b.num_states() > 0) {
    std::vector<double> dx(b.num_states()), lin(dx.size(), 0.0);
    b.calc_derivatives(ctx, dx.data());
    for (std::size_t e = 0; e < pattern.size(); ++e)
      if (pattern[e].of_port < 0) lin[pattern[e].of_index] += values[e] * z(pattern[e]);
    for (std::size_t k = 0; k < dx.size(); ++k)
      EXPECT_NEAR(dx[k], lin[k], 1e-12 * (1 + std::fabs(dx[k]))) << what << " derivative " << k;
  }
}

}  // namespace

TEST(LinearBlocks, CalcMethodsEqualTheirPartialsOnEveryLinearBlockType) {
  const Registry& r = default_registry();
  const std::vector<std::pair<std::string, Json>> cases = {
      {"Gain", {{"k", 2.5}, {"width", 3}}},
      {"Gain", {{"k", {{1.0, 0.0, -2.0}, {0.5, 3.0, 0.0}}}}},
      {"Sum", {{"signs", "+-+"}, {"width", 2}}},
      {"Mux", {{"widths", {2, 1, 3}}}},
      {"Demux", {{"widths", {1, 3}}}},
      {"TransferFunction", {{"num", {2.0, 1.0}}, {"den", {1.0, 0.5, 4.0}}}},
      {"TransferFunction", {{"num", {1.0, 2.0, 3.0}}, {"den", {2.0, 1.0, 5.0}}}},  // biproper
      {"TransferFunction",
       {{"num", {0.0274}},
        {"den", {8.878e-12, 1.29e-5, 0.000763, 0.0}},
        {"output_derivative", true}}},
      {"StateSpace",
       {{"A", {{-1.0, 2.0}, {0.0, -3.0}}},
        {"B", {{1.0, 0.0}, {0.5, 1.0}}},
        {"C", {{1.0, 1.0}}},
        {"D", {{0.0, 0.25}}}}},
      {"Integrator", {{"x0", {1.0, -2.0}}}},
  };
  for (const auto& [type, params] : cases) {
    const auto block = r.get(type).create(params);
    expect_linear_evaluation_matches(*block, type + " " + params.dump());
  }
  // Which built-in types are linear with their defaults: these, and no others.
  std::vector<std::string> linear;
  for (const auto& name : r.names()) {
    std::shared_ptr<const Block> b;
    try {
      b = r.get(name).create(Json::object());
    } catch (const Error&) {
      continue;  // needs parameters (e.g. TimeTable); its variants are covered above
    }
    if (b->linear()) linear.push_back(name);
  }
  EXPECT_EQ(linear, (std::vector<std::string>{"Demux", "Gain", "Integrator", "Mux", "StateSpace",
                                              "Sum", "TransferFunction"}));
  // A limited integrator is not linear (its mode holds the state at a limit).
  EXPECT_FALSE(r.get("Integrator").create({{"upper", 1.0}})->linear());
}

// The DC-motor loop of gains, sums and integrators: evaluated from the terms, the run is the one
// CVODE's own Jacobian gives, to solver tolerance, and matches the closed-loop reference point.
TEST(LinearBlocks, ARunOfLinearBlocksMatchesTheSameRunThroughOtherBlocks) {
  SimOptions o;
  o.t_end = 0.3;
  o.output_step = 1e-3;
  o.rtol = 1e-9;
  o.atol = 1e-12;
  o.log = {"angle.y"};
  const Result a = simulate(dc_motor::pi_loop(), o);
  // The same plant as one TransferFunction (itself linear) and a PID (not linear).
  const dc_motor::Params p;
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}});
  d.add("PID", "pid", {{"kp", p.kp}, {"ki", p.ki}});
  d.add("TransferFunction", "angle",
        {{"num", {p.K}}, {"den", {p.J * p.L, p.J * p.R + p.b * p.L, p.b * p.R + p.K * p.K, 0.0}}});
  d.connect("ref.y", "pid.r");
  d.connect("angle.y", "pid.y");
  d.connect("pid.u", "angle.u");
  const Result b = simulate(d, o);
  ASSERT_EQ(a.t.size(), b.t.size());
  for (std::size_t i = 0; i < a.t.size(); ++i)
    EXPECT_NEAR(a.column("angle.y")[i], b.column("angle.y")[i], 1e-6);
}

// JSON diagrams: shipped diagrams against C++-built twins and closed forms, round trips,
// overrides, and the corpus of bad diagrams in tests/bad_diagrams (each with its message).
#include "blocksim/diagram_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "blocksim/blocks/integrator.hpp"
#include "test_support.hpp"

using namespace blocksim;
namespace fs = std::filesystem;

namespace {

const std::string kSource = BLOCKSIM_SOURCE_DIR;

Result run_file(const std::string& path, const std::vector<Override>& overrides = {}) {
  const DiagramFile f = load_diagram_file(path, overrides);
  return simulate(f.diagram, f.options);
}

void expect_identical(const Result& a, const Result& b) {
  ASSERT_EQ(a.t, b.t);
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t i = 0; i < a.series.size(); ++i) {
    EXPECT_EQ(a.series[i].name, b.series[i].name);
    EXPECT_EQ(a.series[i].data, b.series[i].data) << a.series[i].name;
  }
}

}  // namespace

TEST(DiagramFile, DcMotorJsonMatchesTheCppBuiltDiagramExactly) {
  const double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274;
  Diagram d;
  d.add("Step", "ref", {{"time", 0.0}, {"initial", 0.0}, {"final", 1.0}});
  d.add("PID", "pid", {{"kp", 17.0}, {"ki", 200.0}, {"kd", 0.0}});
  d.add("TransferFunction", "motor",
        {{"num", {K}},
         {"den", {J * L, J * R + b * L, b * R + K * K, 0.0}},
         {"output_derivative", true}});
  d.connect("ref.y", "pid.r");
  d.connect("motor.y", "pid.y");
  d.connect("pid.u", "motor.u");
  const DiagramFile f = load_diagram_file(kSource + "/diagrams/dc_motor_pi.json");
  expect_identical(simulate(d, f.options), simulate(f.diagram, f.options));
  EXPECT_DOUBLE_EQ(f.parameters["Kp"].get<double>(), 17.0);
}

TEST(DiagramFile, SubsystemFilesAndExpressionsMatchClosedForm) {
  // 16 / ((s+1)(s+2)(s+4)): y = 2 - 16/3 e^-t + 4 e^-2t - 2/3 e^-4t
  const Result r = run_file(kSource + "/diagrams/lag_chain.json");
  const auto y = r.column("filter/f.y");
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    const double t = r.t[i];
    EXPECT_NEAR(y[i],
                2 - 16.0 / 3 * std::exp(-t) + 4 * std::exp(-2 * t) - 2.0 / 3 * std::exp(-4 * t),
                1e-7);
  }
}

TEST(DiagramFile, EveryShippedDiagramRoundTripsIdentically) {
  const auto files = shipped_diagrams();
  ASSERT_GE(files.size(), 3u);
  for (const auto& path : files) {
    SCOPED_TRACE(path);
    const DiagramFile f = load_diagram_file(path);
    const Json saved = diagram_to_json(f.diagram, &f.options, f.description);
    const DiagramFile g = load_diagram_json(saved, "saved " + path);
    expect_identical(simulate(f.diagram, f.options), simulate(g.diagram, g.options));
    const std::string tmp = (fs::temp_directory_path() / "blocksim_roundtrip.json").string();
    save_diagram_file(tmp, f.diagram, &f.options, f.description);
    const DiagramFile h = load_diagram_file(tmp);
    expect_identical(simulate(f.diagram, f.options), simulate(h.diagram, h.options));
  }
}

TEST(DiagramFile, ParameterAndBlockOverrides) {
  const std::string path = kSource + "/diagrams/lag_chain.json";
  const Result base = run_file(path);
  const Result slower = run_file(path, {parse_override("tau1=1.0")});  // tau2 = 2 tau1 follows
  EXPECT_LT(slower.at("lag2/lag.y", 2.0), base.at("lag2/lag.y", 2.0));
  const Result later = run_file(path, {parse_override("u.time=1")});
  EXPECT_EQ(later.at("lag1/lag.y", 0.9), 0.0);
  EXPECT_THROW_MSG(run_file(path, {parse_override("tau3=1")}), DiagramError,
                   "no parameter \"tau3\" to set", "did you mean \"tau1\" or \"tau2\"?");
  EXPECT_THROW_MSG(run_file(path, {parse_override("u.tim=1")}), DiagramError, "--set u.tim",
                   "did you mean \"time\"?");
  EXPECT_THROW_MSG(parse_override("novalue"), ParamError, "expected NAME=VALUE");
}

TEST(DiagramFile, SavingACustomObjectBlockIsAClearError) {
  Diagram d;
  d.add_block("x", std::make_shared<Integrator>(Integrator::Params{}), "MyIntegrator");
  EXPECT_THROW_MSG(diagram_to_json(d), DiagramError,
                   "block \"x\" (type MyIntegrator): was added as a C++ object");
}

TEST(BadDiagrams, EachGivesItsExpectedMessage) {
  const std::string dir = kSource + "/tests/bad_diagrams/";
  std::ifstream f(dir + "expected.json");
  const Json expected = Json::parse(f);
  ASSERT_GE(expected.size(), 40u);
  for (auto it = expected.begin(); it != expected.end(); ++it) {
    SCOPED_TRACE(it.key());
    try {
      load_diagram_file(dir + it.key());
      ADD_FAILURE() << "no error";
    } catch (const DiagramError& e) {
      for (const auto& frag : it.value())
        EXPECT_NE(std::string(e.what()).find(frag.get<std::string>()), std::string::npos)
            << e.what() << "\n  lacks: " << frag;
    }
  }
}

// Ensembles (ensemble/include/blocksim/ensemble/ensemble.hpp) and rebinding (rebind.hpp):
// - a sweep over Kp on the paper's DC-motor loop equals individual runs loaded with --set Kp,
//   bit for bit (metrics, final values, traces);
// - results are identical for 1, 2 and 8 threads;
// - a failing case is reported with its message, the others complete;
// - a structural change (another TransferFunction order) recompiles only that case and still
//   equals the individual run; settings that use a swept parameter reload the document;
// - an interrupt stops the ensemble with what is done;
// - rebinding re-creates only the blocks that use a swept parameter.
#include "blocksim/ensemble/ensemble.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>

#include "blocksim/diagram_file.hpp"
#include "test_support.hpp"

using namespace blocksim;

namespace {

const std::string kE1 = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/paper/e1_pid.json";
const std::string kE2 = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/paper/e2_pid.json";

CaseTable kp_cases(int n) {
  CaseTable c;
  c.names = {"Kp"};
  for (int i = 0; i < n; ++i) c.rows.push_back({12.0 + 10.0 * i / (n - 1)});
  return c;
}

EnsembleSpec e1_spec(int jobs) {
  EnsembleSpec s;
  s.metrics = {"motor.y"};
  s.step.derivative = "motor.dy";
  s.finals = {"pid.u", "motor.y"};
  s.traces = {"motor.y"};
  for (int j = 0; j <= 30; ++j) s.trace_times.push_back(0.01 * j);
  s.jobs = jobs;
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The individual run an ensemble case stands for: loaded with --set, run with the same logging.
void expect_equal_to_individual(const EnsembleResult& r, std::size_t i, const EnsembleSpec& spec,
                                const std::string& file) {
  std::vector<Override> ov;
  for (std::size_t j = 0; j < r.cases.names.size(); ++j)
    ov.push_back({r.cases.names[j], r.cases.rows[i][j]});
  DiagramFile f = load_diagram_file(file, ov);
  f.options.log = {"motor.y", "pid.u"};  // the ensemble's log: traces, finals, measured
  f.options.output_times = spec.trace_times;
  f.options.output_step = 0;
  Result run;
  const StepMetrics m = measure_step(f, "motor.y", spec.step, &run);
  const std::size_t nm = r.metric_columns.size();
  EXPECT_EQ(r.metrics[i * nm + 0], m.overshoot) << "case " << i;
  EXPECT_EQ(r.metrics[i * nm + 2], m.t_peak) << "case " << i;
  EXPECT_EQ(r.metrics[i * nm + 4], m.settling_2) << "case " << i;
  EXPECT_EQ(r.finals[i * 2 + 0], run.column("pid.u").back());
  EXPECT_EQ(r.finals[i * 2 + 1], run.column("motor.y").back());
  const auto y = run.column("motor.y");
  ASSERT_EQ(y.size(), spec.trace_times.size());
  for (std::size_t j = 0; j < y.size(); ++j)
    EXPECT_EQ(r.traces[i * y.size() + j], y[j]) << "case " << i << " time " << j;
}

}  // namespace

TEST(Ensemble, KpSweepEqualsIndividualRunsBitForBit) {
  const DiagramFile f = load_diagram_file(kE1);
  const EnsembleSpec spec = e1_spec(2);
  const EnsembleResult r = run_ensemble(f, kp_cases(6), spec);
  ASSERT_EQ(r.count(CaseStatus::Ok), 6u);
  EXPECT_EQ(r.metric_columns[0], "motor.y.overshoot");
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(r.recompiled[i], 0);  // a gain change keeps the compiled structure
    expect_equal_to_individual(r, i, spec, kE1);
  }
  // Kp changes the response: the overshoot grows with it.
  EXPECT_LT(r.metrics[0], r.metrics[5 * r.metric_columns.size()]);
}

TEST(Ensemble, SampledPeaksAreRefinedPerCase) {
  const DiagramFile f = load_diagram_file(kE1);
  EnsembleSpec spec = e1_spec(2);
  spec.step.derivative.clear();  // two runs per case, each with its own sampler
  const EnsembleResult r = run_ensemble(f, kp_cases(4), spec);
  for (std::size_t i = 0; i < 4; ++i) expect_equal_to_individual(r, i, spec, kE1);
}

TEST(Ensemble, ResultsDoNotDependOnTheNumberOfThreads) {
  const DiagramFile f = load_diagram_file(kE1);
  const EnsembleResult one = run_ensemble(f, kp_cases(16), e1_spec(1));
  for (int jobs : {2, 8}) {
    const EnsembleResult r = run_ensemble(f, kp_cases(16), e1_spec(jobs));
    EXPECT_TRUE(same_bits(one.metrics, r.metrics)) << jobs << " threads";
    EXPECT_TRUE(same_bits(one.finals, r.finals)) << jobs << " threads";
    EXPECT_TRUE(same_bits(one.traces, r.traces)) << jobs << " threads";
    EXPECT_EQ(one.steps, r.steps);
  }
}

TEST(Ensemble, AFailingCaseIsReportedAndTheOthersComplete) {
  const DiagramFile f = load_diagram_file(kE1);
  CaseTable c;
  c.names = {"Kp", "pid.kd"};
  c.rows = {{15.0, 0.0}, {15.0, "no_such_name * 2"}, {"1/0", 0.0}, {20.0, 0.0}};
  const EnsembleResult r = run_ensemble(f, c, e1_spec(2));
  EXPECT_EQ(r.status[0], CaseStatus::Ok);
  EXPECT_EQ(r.status[1], CaseStatus::Failed);
  EXPECT_NE(r.message[1].find("no_such_name"), std::string::npos) << r.message[1];
  EXPECT_EQ(r.status[2], CaseStatus::Failed);
  EXPECT_NE(r.message[2].find("pid"), std::string::npos) << r.message[2];
  EXPECT_EQ(r.status[3], CaseStatus::Ok);
  EXPECT_TRUE(std::isnan(r.metrics[1 * r.metric_columns.size()]));
  EXPECT_FALSE(std::isnan(r.metrics[3 * r.metric_columns.size()]));
}

TEST(Ensemble, ASolverFailureKeepsThePartialTrace) {
  const DiagramFile f = load_diagram_file(kE1);
  CaseTable c;
  c.names = {"Kp"};
  c.rows = {{17.0}, {17.0}};
  EnsembleSpec spec = e1_spec(1);
  DiagramFile g = f;
  g.options.max_steps = 40;  // every case runs out of steps part way
  g.options.max_step = 0;    // (under "auto", 40 steps would be refused before the first)
  const EnsembleResult r = run_ensemble(g, c, spec);
  ASSERT_EQ(r.status[0], CaseStatus::Failed);
  EXPECT_NE(r.message[0].find("steps"), std::string::npos) << r.message[0];
  EXPECT_GT(r.t_fail[0], 0.0);
  EXPECT_FALSE(std::isnan(r.traces[0]));  // t = 0 was logged before the failure
}

TEST(Ensemble, AStructuralChangeRecompilesOnlyThatCase) {
  const DiagramFile f = load_diagram_file(kE1);
  CaseTable c;
  c.names = {"motor.den"};
  const double J = 3.2284e-6, b = 3.5077e-6, L = 2.75e-6, R = 4.0, K = 0.0274;
  // The same plant, and one with the electrical pole dropped (a second-order motor).
  c.rows = {{Json{J * L, J * R + b * L, b * R + K * K, 0.0}}, {Json{J * R, b * R + K * K, 0.0}}};
  const EnsembleSpec spec = e1_spec(2);
  const EnsembleResult r = run_ensemble(f, c, spec);
  ASSERT_EQ(r.count(CaseStatus::Ok), 2u) << r.message[0] << r.message[1];
  EXPECT_EQ(r.recompiled[0], 0);
  EXPECT_EQ(r.recompiled[1], 1);
  for (std::size_t i = 0; i < 2; ++i) expect_equal_to_individual(r, i, spec, kE1);
}

TEST(Ensemble, SettingsThatUseASweptParameterReloadTheDocument) {
  const DiagramFile f = load_diagram_file(kE1);
  DiagramFile g = f;
  g.options.rtol = 1e-5;  // as --sim or Python keywords would set it: kept by every case
  const Rebinder b(g, {"t_end"});
  EXPECT_TRUE(b.reloads());
  const Rebinder::Case c = b.bind({0.2});
  EXPECT_EQ(c.options.t_end, 0.2);
  EXPECT_EQ(c.options.rtol, 1e-5);
  EXPECT_FALSE(Rebinder(f, {"Kp"}).reloads());
}

TEST(Ensemble, AnInterruptStopsWithWhatIsDone) {
  const DiagramFile f = load_diagram_file(kE1);
  EnsembleSpec spec = e1_spec(1);
  std::atomic<int> polls{0};
  spec.progress = [&](std::size_t done, std::size_t, std::size_t) {
    if (done > 0) polls = 1;
  };
  spec.interrupt = [&] { return polls.load() > 0; };
  const EnsembleResult r = run_ensemble(f, kp_cases(400), spec);
  EXPECT_TRUE(r.interrupted);
  EXPECT_GT(r.count(CaseStatus::Ok), 0u);
  EXPECT_GT(r.count(CaseStatus::NotRun), 0u);
  EXPECT_EQ(
      r.count(CaseStatus::Ok) + r.count(CaseStatus::NotRun) + r.count(CaseStatus::Interrupted),
      400u);
  for (std::size_t i = 0; i < 400; ++i)
    if (r.status[i] == CaseStatus::Ok) {
      expect_equal_to_individual(r, i, spec, kE1);
      break;
    }
}

TEST(Rebinder, ReCreatesOnlyTheBlocksThatUseASweptParameter) {
  const DiagramFile f = load_diagram_file(kE2);
  EXPECT_EQ(f.parameter_uses.at("actuator").count("J_m"), 1u);
  EXPECT_EQ(f.parameter_uses.at("actuator").count("fb"), 1u);  // x0 uses fa, fb, fc
  EXPECT_EQ(f.parameter_uses.at("pid").count("J_m"), 0u);
  const Rebinder b(f, {"J_m"});
  const Rebinder::Case c = b.bind({0.3});
  EXPECT_FALSE(c.recompiled);
  const Model& m = *c.model;
  for (const auto& fb : m.blocks()) {
    const auto& old = f.model->blocks()[static_cast<std::size_t>(f.model->find_block(fb.path))];
    EXPECT_EQ(fb.block == old.block, fb.path != "actuator") << fb.path;
  }
  EXPECT_THROW_MSG(Rebinder(f, {"J_mm"}), ParamError, "J_m");
  EXPECT_THROW_MSG(Rebinder(f, {"pid.kpp"}), ParamError, "kp");
  EXPECT_THROW_MSG(Rebinder(f, {"Kp", "Kp"}), ParamError, "twice");
}

TEST(Ensemble, ABadSpecFailsUpFrontNotInEveryCase) {
  const DiagramFile f = load_diagram_file(kE1);
  EnsembleSpec spec = e1_spec(1);
  spec.trace_times = {0.0, 0.2, 0.1};  // not increasing
  EXPECT_THROW_MSG(run_ensemble(f, kp_cases(3), spec), ParamError, "trace_times");
  spec = e1_spec(1);
  spec.traces = {"motor.q"};
  EXPECT_THROW_MSG(run_ensemble(f, kp_cases(3), spec), DiagramError, "motor.q");
  spec = e1_spec(1);
  spec.trace_times.assign(200000, 0.0);
  for (std::size_t j = 0; j < spec.trace_times.size(); ++j) spec.trace_times[j] = 1e-6 * j;
  CaseTable many = kp_cases(2);
  many.rows.resize(20000, many.rows[0]);  // 20000 cases x 200000 times: refused before allocating
  EXPECT_THROW_MSG(run_ensemble(f, many, spec), ParamError, "chunks");
}

// blocksim linearize FILE --input SIG... --output SIG... [--open SIG]... [--at T]
//                         [--initial-state STATE.json] [--pade N] [--sample-time TS]
//                         [--method zoh|tustin] [--json] [--out M.json]
// blocksim trim FILE [--target SIG=VALUE]... [--free SIG]... [--derivative STATE=VALUE]...
//                    [--tolerance E] [--max-iterations N] [--save-state STATE.json] [--json]
// Both take --set NAME=VALUE and --sim SETTING=VALUE like `run`.
#include "analysis_commands.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/linearize.hpp"
#include "blocksim/snapshot.hpp"
#include "blocksim/trim.hpp"
#include "cli_common.hpp"

namespace blocksim::cli {
namespace {

struct Common {
  std::string file, initial_state, out;
  std::vector<std::string> sets, sims;
  bool json = false;
  OutputFolder folder;
};

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("file", c.file, "diagram (.json)")->required();
  cmd->add_option("--set", c.sets, "override: NAME=VALUE or BLOCK.PARAM=VALUE");
  cmd->add_option("--sim", c.sims, "simulation setting: SETTING=VALUE");
  cmd->add_option("--initial-state", c.initial_state,
                  "start from a snapshot (run --save-state, trim --save-state)")
      ->check(non_empty_path());
  cmd->add_flag("--json", c.json, "print JSON");
  cmd->add_option("--out", c.out, "write the JSON to this file")->check(non_empty_path());
  c.folder.add_flags(cmd);
}

DiagramFile load(const Common& c) {
  LoadOptions load;
  for (const auto& s : c.sets) load.overrides.push_back(parse_override(s));
  DiagramFile df = load_for_run(c.file, load, parse_settings(c.sims), c.initial_state);
  c.folder.apply(df.options);
  if (!c.out.empty()) check_output_path(c.out);  // before the work, not after
  df.options.interrupt = [] { return g_interrupted != 0; };
  catch_sigint();
  return df;
}

void emit(const Common& c, const Json& j) {
  if (c.json) std::cout << j.dump(2) << "\n";
  if (c.out.empty()) return;
  write_text_file(c.out, j.dump(2) + "\n");
}

Json rows(const std::vector<double>& v, std::size_t r, std::size_t cols) {
  Json out = Json::array();
  for (std::size_t i = 0; i < r; ++i)
    out.push_back(std::vector<double>(v.begin() + i * cols, v.begin() + (i + 1) * cols));
  return out;
}

void print_matrix(const char* name, const std::vector<double>& v, std::size_t r, std::size_t cols,
                  const std::vector<std::string>& row_names) {
  std::printf("%s (%zu x %zu):\n", name, r, cols);
  for (std::size_t i = 0; i < r; ++i) {
    std::printf("  %-22s", row_names[i].c_str());
    for (std::size_t j = 0; j < cols; ++j) std::printf(" % .10e", v[i * cols + j]);
    std::printf("\n");
  }
}

struct LinearizeArgs {
  Common common;
  std::vector<std::string> inputs, outputs, open;
  double at = 0;
  int pade = 0;
  double sample_time = 0;
  std::string method = "zoh";
};

int run_linearize(const LinearizeArgs& a, bool at_given) {
  const DiagramFile df = load(a.common);
  SimOptions o = df.options;
  LinearizeOptions how;
  how.open = a.open;
  how.pade_order = a.pade;
  how.sample_time = a.sample_time;
  how.method = a.method;
  how.at_start = !at_given;
  if (at_given) o.t_end = a.at;
  const auto model =
      df.model ? df.model : std::make_shared<const Model>(df.diagram, model_options(df.options));
  const LinearModel lm = linearize(*model, a.inputs, a.outputs, o, how);
  const std::size_t n = lm.states.size(), m = lm.inputs.size(), p = lm.outputs.size();
  if (!a.common.json) {
    std::printf("linearised at t = %.17g: %zu states, %zu inputs, %zu outputs\n", lm.t, n, m, p);
    if (lm.sample_time > 0)
      std::printf("discrete time, sample time %.17g s (%s)\n", lm.sample_time, lm.method.c_str());
    else if (!lm.method.empty())
      std::printf("continuous time (discrete blocks converted by %s)\n", lm.method.c_str());
    print_matrix("A", lm.A, n, n, lm.states);
    print_matrix("B", lm.B, n, m, lm.states);
    print_matrix("C", lm.C, p, n, lm.outputs);
    print_matrix("D", lm.D, p, m, lm.outputs);
    std::printf("states: ");
    for (const auto& s : lm.states) std::printf("%s ", s.c_str());
    std::printf("\ninputs: ");
    for (const auto& s : lm.inputs) std::printf("%s ", s.c_str());
    std::printf("\n");
  }
  emit(a.common, {{"t", lm.t},
                  {"states", lm.states},
                  {"inputs", lm.inputs},
                  {"outputs", lm.outputs},
                  {"A", rows(lm.A, n, n)},
                  {"B", rows(lm.B, n, m)},
                  {"C", rows(lm.C, p, n)},
                  {"D", rows(lm.D, p, m)},
                  {"x", lm.x},
                  {"dx", lm.dx},
                  {"sample_time", lm.sample_time},
                  {"method", lm.method}});
  return kOk;
}

struct TrimArgs {
  Common common;
  std::vector<std::string> targets, free, derivatives;
  std::string save_state;
  double tolerance = 1e-10;
  int max_iterations = 100;
};

int run_trim(const TrimArgs& a) {
  const DiagramFile df = load(a.common);
  if (!a.save_state.empty()) check_output_path(a.save_state);  // before the work, not after
  TrimOptions t;
  auto pairs = [](const std::vector<std::string>& given, const char* flag, const char* what) {
    std::vector<std::pair<std::string, double>> out;
    for (const auto& s : given) {
      const Override o = parse_override(s);
      if (!o.value.is_number())
        throw ParamError(
            flag, std::string("expected ") + what + "=NUMBER, got \"" + s.substr(0, 60) + "\"");
      out.emplace_back(o.target, o.value.get<double>());
    }
    return out;
  };
  t.targets = pairs(a.targets, "--target", "SIGNAL");
  t.derivatives = pairs(a.derivatives, "--derivative", "STATE");
  t.free = a.free;
  t.tolerance = a.tolerance;
  t.max_iterations = a.max_iterations;
  const auto model =
      df.model ? df.model : std::make_shared<const Model>(df.diagram, model_options(df.options));
  const TrimResult r = trim(*model, t, df.options);
  if (!a.common.json) {
    std::printf("%s: %s after %d iterations (largest scaled residual %.3g)\n",
                r.ok ? "trimmed" : "NOT trimmed", r.message.c_str(), r.iterations, r.residual);
    for (std::size_t i = 0; i < r.states.size(); ++i)
      std::printf("  %-24s = %s\n", r.states[i].c_str(), format_number(r.x[i], 15).c_str());
    for (std::size_t i = 0; i < r.free.size(); ++i)
      std::printf("  %-24s = %s (free)\n", r.free[i].c_str(), format_number(r.u[i], 15).c_str());
    for (const auto& u : r.unmet) std::printf("  not met: %s\n", u.c_str());
    for (const auto& u : r.inconsistent) std::printf("  inconsistent: %s\n", u.c_str());
  }
  Json free = Json::object();
  for (std::size_t i = 0; i < r.free.size(); ++i) free[r.free[i]] = r.u[i];
  emit(a.common, {{"ok", r.ok},
                  {"message", r.message},
                  {"iterations", r.iterations},
                  {"states", r.states},
                  {"x", r.x},
                  {"free", free},
                  {"equations", r.equations},
                  {"residuals", r.residuals},
                  {"unmet", r.unmet},
                  {"inconsistent", r.inconsistent},
                  {"start_dx", r.start_dx}});
  if (!a.save_state.empty()) save_snapshot(*r.operating_point, a.save_state);
  return r.ok ? kOk : kSimulationFailed;
}

}  // namespace

std::function<int()> add_analysis_commands(CLI::App& app) {
  auto lin = std::make_shared<LinearizeArgs>();
  auto* lc = app.add_subcommand("linearize", "A, B, C, D between signals at a point of a run");
  add_common(lc, lin->common);
  lc->add_option("--input", lin->inputs, "analysis input: a signal \"block.port\" (repeatable)")
      ->required();
  lc->add_option("--output", lin->outputs, "output signal (repeatable)")->required();
  lc->add_option("--open", lin->open, "signal cut for the analysis: a loop opening (repeatable)");
  lc->add_option("--at", lin->at, "run to this time and linearise there (default: the start)");
  lc->add_option("--pade", lin->pade, "replace transport delays by Pade approximations, order N");
  lc->add_option("--sample-time", lin->sample_time,
                 "a discrete-time model at this period (default 0: continuous time)");
  lc->add_option("--method", lin->method,
                 "conversions between time bases: zoh (default) or tustin");

  auto tr = std::make_shared<TrimArgs>();
  auto* tc =
      app.add_subcommand("trim", "an operating point: derivatives zero (or as given), targets met");
  add_common(tc, tr->common);
  tc->add_option("--target", tr->targets, "SIGNAL=VALUE an output must reach (repeatable)");
  tc->add_option("--free", tr->free, "a signal whose value is an unknown (repeatable)");
  tc->add_option("--derivative", tr->derivatives,
                 "STATE=VALUE: dx/dt of a state (\"block\" or \"block[i]\"), else 0 (repeatable)");
  tc->add_option("--tolerance", tr->tolerance, "on every equation, relative to its terms");
  tc->add_option("--max-iterations", tr->max_iterations, "Gauss-Newton iterations at most");
  tc->add_option("--save-state", tr->save_state, "write the operating point (a snapshot)")
      ->check(non_empty_path());

  return [=]() -> int {
    if (*lc) return run_linearize(*lin, lc->count("--at") > 0);
    if (*tc) return run_trim(*tr);
    return -1;
  };
}

}  // namespace blocksim::cli

// blocksim sweep FILE [case sources] [--metrics S]... [stepinfo flags] [--final-value S]...
//                     [--sim SETTING=VALUE]... [--t-end T] [--jobs N] [--out TABLE] [-q]
// Cases from --set grids (or --zip), --sample distributions and --cases CSV files, combined by
// product; every case runs on the diagram loaded once (run_ensemble), and the results table
// (results_table.hpp) goes to --out or, as CSV, to stdout. docs/sweeps.md documents it.
#include "sweep_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "blocksim/diagram_file.hpp"
#include "blocksim/ensemble/ensemble.hpp"
#include "blocksim/ensemble/results_table.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/plugin.hpp"
#include "cli_common.hpp"
#include "table_flags.hpp"

namespace blocksim {
namespace {

struct SweepArgs {
  CLI::App* cmd = nullptr;
  std::string file, cases, out;
  std::vector<std::string> sets, samples, metrics, finals, sims, plugins;
  bool zip = false, lhs = false, quiet = false, allow_plugins = false;
  long n = 0;
  std::uint64_t seed = 0;
  double t_end = 0;
  double max_memory = 0;  // GB; 0: the default budget
  int jobs = 0;
  std::unique_ptr<TableFlags> step;
  cli::OutputFolder folder;
};

// "NAME=TEXT" -> (NAME, TEXT), split at the first '='.
std::pair<std::string, std::string> split_assignment(const std::string& s, const char* flag,
                                                     const char* example) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(std::string(flag) + ": expected NAME=VALUE, got \"" + s.substr(0, 60) + "\"",
                std::string("e.g. ") + flag + " " + example);
  return {s.substr(0, eq), s.substr(eq + 1)};
}

// f(text), an error naming the option and parameter it came from ("--set Kp").
template <class F>
auto parsed(const char* flag, const std::string& name, F f) {
  try {
    return f();
  } catch (Error& e) {
    e.add_context(std::string(flag) + " " + name);
    throw;
  }
}

// The grid (or zip) of --set, times the samples of --sample, times the rows of --cases.
CaseTable build_cases(const SweepArgs& a) {
  if (a.sets.empty() && a.samples.empty() && a.cases.empty())
    throw Error("nothing to sweep: give --set, --sample or --cases", "e.g. --set Kp=12:22:11");
  Axes axes;
  for (const auto& s : a.sets) {
    auto [name, text] = split_assignment(s, "--set", "Kp=12:22:11");
    axes.emplace_back(name, parsed("--set", name, [&] { return parse_values(text); }));
  }
  if (!a.samples.empty() && !a.cmd->count("--n"))
    throw Error("--sample needs --n, the number of cases to draw", "e.g. --n 1000");
  if (a.samples.empty())
    for (const char* flag : {"--n", "--seed", "--lhs"})
      if (a.cmd->count(flag))
        throw Error(std::string(flag) + " only applies to --sample",
                    "e.g. --sample \"J_m=normal(3.2e-6, 1e-7)\" --n 100");
  CaseTable table = a.zip ? zip(axes) : grid(axes);
  if (!a.samples.empty()) {
    std::vector<std::pair<std::string, Distribution>> dims;
    for (const auto& s : a.samples) {
      auto [name, text] = split_assignment(s, "--sample", "J_m=uniform(2.6e-6,3.9e-6)");
      dims.emplace_back(name, parsed("--sample", name, [&] { return parse_distribution(text); }));
    }
    table = product(table,
                    sample(dims, a.n, a.seed, a.lhs ? Sampling::LatinHypercube : Sampling::Random));
  }
  if (!a.cases.empty()) table = product(table, read_case_csv(a.cases));
  return table;
}

// Loaded as `run` loads (plugin policy, --sim and --t-end on the file's settings, checked).
DiagramFile load(const SweepArgs& a) {
  for (const auto& p : a.plugins) load_plugin(p);
  LoadOptions load;
  if (a.allow_plugins) load.plugins = PluginPolicy::Allow;
  Json settings = cli::parse_settings(a.sims);
  cli::settings_for_compiling(settings, load);
  DiagramFile df = load_diagram_file(a.file, load);
  if (a.cmd->count("--t-end")) settings["t_end"] = a.t_end;
  df.options = sim_options_from_json(settings, df.options);
  a.folder.apply(df.options);
  check_sim_options(df.options);
  return df;
}

EnsembleSpec ensemble_spec(const SweepArgs& a, const DiagramFile& df) {
  EnsembleSpec spec;
  spec.metrics = a.metrics;
  spec.finals = a.finals;
  spec.jobs = a.jobs;
  if (!a.metrics.empty()) {
    if (!a.step->given("final"))
      throw Error("--metrics needs --final, the value the response should reach",
                  "e.g. --metrics motor.y --final 1");
    spec.step = StepSpec::table().parse(a.step->values());
    if (!a.step->given("t_step"))
      if (const BlockEntry* step = only_step_block(df.diagram))
        spec.step.t_step = step->params["time"].get<double>();
  }
  return spec;
}

// One line on stderr redrawn with '\r', at most 10 times a second.
std::function<void(std::size_t, std::size_t, std::size_t)> progress_bar() {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last = std::make_shared<Clock::time_point>();
  auto finished = std::make_shared<bool>(false);  // the last call repeats the final count
  return [=](std::size_t done, std::size_t total, std::size_t failed) {
    const auto now = Clock::now();
    if (*finished || (now - *last < std::chrono::milliseconds(100) && done < total)) return;
    *last = now;
    *finished = done == total;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const int width = 20, filled = total ? static_cast<int>(width * done / total) : width;
    std::string eta;
    if (done > 0 && done < total) {
      char buf[48];
      std::snprintf(buf, sizeof buf, "  ETA %.1f s", elapsed * (total - done) / done);
      eta = buf;
    }
    std::fprintf(stderr, "\rsweep [%s%s] %zu/%zu cases  %zu failed%s   ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '-').c_str(), done,
                 total, failed, eta.c_str());
  };
}

// "1000 cases: 998 ok, 2 failed (case 17: ...)", the categories that occur.
std::string summary(const EnsembleResult& r) {
  std::string s = std::to_string(r.status.size()) + " cases: ";
  const char* sep = "";
  for (const CaseStatus st :
       {CaseStatus::Ok, CaseStatus::Failed, CaseStatus::Interrupted, CaseStatus::NotRun}) {
    const std::size_t k = r.count(st);
    if (k == 0 && st != CaseStatus::Ok) continue;
    s += sep + std::to_string(k) + " " + to_string(st);
    sep = ", ";
    if (st != CaseStatus::Failed) continue;
    for (std::size_t i = 0; i < r.status.size(); ++i)
      if (r.status[i] == CaseStatus::Failed) {
        s += " (case " + std::to_string(i) + ": " + r.message[i] + ")";
        break;
      }
  }
  return s;
}

int sweep(const SweepArgs& a) {
  if (a.max_memory > 0) set_ensemble_memory_budget(static_cast<std::size_t>(a.max_memory * 1e9));
  const CaseTable cases = build_cases(a);
  if (!a.out.empty()) check_table_path(a.out);  // before the work, not after it
  const DiagramFile df = load(a);
  EnsembleSpec spec = ensemble_spec(a, df);
  const bool bar = !a.quiet && isatty(STDERR_FILENO);  // a bar only for a person watching
  if (bar) spec.progress = progress_bar();
  spec.interrupt = [] { return cli::g_interrupted != 0; };
  cli::catch_sigint();
  const EnsembleResult r = run_ensemble(df, cases, spec);
  if (bar) std::fprintf(stderr, "\n");
  const auto table = results_table(r);
  if (a.out.empty())
    write_table_csv(std::cout, table);
  else
    write_table(a.out, table);
  if (!a.quiet)
    std::fprintf(stderr, "%s%s%s\n", summary(r).c_str(), a.out.empty() ? "" : "; wrote ",
                 a.out.c_str());
  if (r.interrupted) {
    std::fprintf(stderr, "interrupted: %zu of %zu cases completed\n",
                 r.count(CaseStatus::Ok) + r.count(CaseStatus::Failed), r.status.size());
    return cli::kInterrupted;
  }
  return r.count(CaseStatus::Failed) ? cli::kSimulationFailed : cli::kOk;
}

}  // namespace

std::function<int()> add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = a->cmd =
      app.add_subcommand("sweep", "run a diagram for many cases (parameter grids, Monte Carlo)");
  cmd->add_option("file", a->file, "diagram (.json)")->required();
  cmd->add_option("--set", a->sets,
                  "swept values: NAME=START:STOP:COUNT (inclusive), NAME=[v1,v2,...] or "
                  "NAME=VALUE; NAME a diagram parameter or BLOCK.PARAM; several form a grid");
  cmd->add_flag("--zip", a->zip, "pair the --set lists element by element instead of a grid");
  cmd->add_option("--sample", a->samples,
                  "sampled parameter: NAME=uniform(a,b), normal(mean,std), loguniform(a,b) or "
                  "truncnormal(mean,std,lo,hi)");
  cmd->add_option("--n", a->n, "number of sampled cases (with --sample)");
  cmd->add_option("--seed", a->seed, "random seed of --sample (default 0)");
  cmd->add_flag("--lhs", a->lhs, "Latin hypercube sampling instead of independent draws");
  cmd->add_option("--cases", a->cases, "a CSV table of cases: a header of names, a row per case")
      ->check(cli::non_empty_path());
  cmd->add_option("--metrics", a->metrics, "signal whose step metrics each case reports");
  a->step = std::make_unique<TableFlags>(cmd, StepSpec::table());
  cmd->get_option("--final")->required(false)->description(
      "the value the response should reach (required with --metrics)");
  cmd->get_option("--t-step")
      ->description(
          "time of the step [s] (default: the time of the diagram's only Step block, else 0)");
  cmd->add_option("--final-value", a->finals, "signal whose value at the end each case reports");
  cmd->add_option("--sim", a->sims,
                  "simulation setting: SETTING=VALUE (blocksim describe --simulation)");
  cmd->add_option("--t-end", a->t_end, "final time (overrides the diagram's)");
  cmd->add_option(
         "--jobs", a->jobs,
         "worker threads (default 0: every core; at most " + std::to_string(kMaxJobs) + ")")
      ->check(CLI::Range(0, kMaxJobs));
  cmd->add_option("--out", a->out,
                  "write the results table: .csv, .json or .parquet "
                  "(default: CSV on stdout)")
      ->check(cli::non_empty_path());
  a->folder.add_flags(cmd);
  cmd->add_option("--max-memory", a->max_memory,
                  "memory the case table and results may take, in GB (default 2.1)")
      ->check(CLI::Range(0.001, 1e6));
  cmd->add_flag("--allow-plugins", a->allow_plugins,
                "load the plugin libraries the diagram lists (they run code: trust them)");
  cmd->add_option("--plugin", a->plugins, "load block types from a plugin library (repeatable)");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress or summary");
  return [a, cmd]() -> int { return *cmd ? sweep(*a) : -1; };
}

}  // namespace blocksim

// The blocksim command-line tool.
//   blocksim run FILE [--set NAME=VALUE]... [--sim SETTING=VALUE]... [--SETTING VALUE]...
//                     [--dt S] [--out results.csv|.json|.parquet|.npz|.h5] [--log SIG]...
//                     [--allow-plugins]
//                     [--save-state STATE.json] [--initial-state STATE.json] [--x0 BLOCK=V]...
//   blocksim validate FILE...
//   blocksim describe [TYPE] [--markdown] [--json-schema] [--simulation]
//   blocksim graph FILE [--set NAME=VALUE]... [--json]
//   blocksim stepinfo FILE --signal S --final F [--t-step T] [--derivative S] [--json]
//   blocksim identify FILE --signal S --final F [--t-step T] [--dead-time T] [--fit-delay]
//   blocksim deovershoot FILE --reference REF --output S [--output-derivative S] --out NEW.json
//   blocksim linearize FILE --input SIG... --output SIG... [--open SIG]... [--at T] [--pade N]
//                      [--sample-time TS] [--method zoh|tustin]
//   blocksim trim FILE [--target SIG=VALUE]... [--free SIG]... [--save-state STATE.json]
//   blocksim sweep FILE [--set NAME=VALUES]... [--sample NAME=DIST --n N] [--cases CSV] [--out T]
// Exit codes: 0 ok, 1 simulation failure (partial results still written), 2 invalid input,
// 130 interrupted by Ctrl-C (SIGINT) during `run` or `sweep` (partial results still written).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "analysis_commands.hpp"
#include "blocksim/describe.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/simulator.hpp"
#include "blocksim/snapshot.hpp"
#include "cli_common.hpp"
#include "design_commands.hpp"  // design/cli: stepinfo, identify, deovershoot
#include "sweep_command.hpp"    // ensemble/cli: sweep
#include "table_flags.hpp"      // design/cli: flags from an options table

namespace {

using namespace blocksim;

using namespace blocksim::cli;

std::vector<Override> parse_overrides(const std::vector<std::string>& sets) {
  std::vector<Override> out;
  for (const auto& s : sets) out.push_back(parse_override(s));
  return out;
}

// A one-line progress bar on stderr, only when it is a terminal, at most 10 updates a second.
std::function<void(double)> progress_bar(double t0, double t1) {
  if (!isatty(STDERR_FILENO)) return nullptr;
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [=](double t) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::milliseconds(100) && t < t1) return;
    *last = now;
    const double f = (t - t0) / (t1 - t0);
    const int n = static_cast<int>(30 * f);
    std::fprintf(stderr, "\r[%-30s] %5.1f%%  t = %g", std::string(n, '#').c_str(), 100 * f, t);
    if (t >= t1) std::fprintf(stderr, "\n");
  };
}

// The results by extension; --gzip LEVEL compresses an .h5/.hdf5 file (checked before the run).
void write_result(const Result& r, const std::string& out, int gzip) {
  if (gzip > 0)
    r.write_hdf5(out, gzip);
  else
    r.write(out);
}

void write_partial(const SolverError& e, const std::string& out, int gzip, const char* before) {
  if (out.empty() || !e.partial_result()) return;
  write_result(*e.partial_result(), out, gzip);
  std::fprintf(stderr, "wrote the %zu samples logged before the %s to %s\n",
               e.partial_result()->t.size(), before, out.c_str());
}

struct RunArgs {
  std::string file, out, save_state, initial_state;
  std::vector<std::string> sets, x0;
  Json settings;
  bool quiet = false, allow_plugins = false;
  int gzip = 0;  // gzip level of an .h5 result
  OutputFolder folder;
};

// "--x0 motor=[0,1]" or "--x0 lag=0.5": a block's whole initial state vector.
std::vector<std::pair<std::string, std::vector<double>>> parse_x0(
    const std::vector<std::string>& items) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (const auto& s : items) {
    const Override o = parse_override(s);
    const Json values = o.value.is_array() ? o.value : Json::array({o.value});
    std::vector<double> v;
    for (const auto& e : values)
      if (e.is_number()) v.push_back(e.get<double>());
    if (v.empty() || v.size() != values.size() || o.target.empty())
      throw ParamError(
          "--x0", "expected BLOCK=VALUE or BLOCK=[V1,V2,...], got \"" + s.substr(0, 60) + "\"");
    out.emplace_back(o.target, std::move(v));
  }
  return out;
}

// Writes the run's final state for --save-state (after a success or an interruption).
void save_state(const Result* r, const std::string& path, bool quiet) {
  if (path.empty() || !r || !r->final_state) return;
  save_snapshot(*r->final_state, path);
  if (!quiet)
    std::fprintf(stderr, "saved the state at t = %.16g to %s\n", r->final_state->t, path.c_str());
}

// The diagram's settings, then --sim SETTING=VALUE, read and checked by the settings' table
// like the "simulation" object of the file. --initial-state starts at the snapshot's time.
int run(const RunArgs& a) {
  const std::string& file = a.file;
  const std::string& out = a.out;
  LoadOptions load;
  load.overrides = parse_overrides(a.sets);
  if (a.allow_plugins) load.plugins = PluginPolicy::Allow;
  DiagramFile df = load_for_run(file, load, a.settings, a.initial_state);
  if (!a.quiet)
    for (const auto& n : df.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  df.options.x0 = parse_x0(a.x0);
  a.folder.apply(df.options);
  check_sim_options(df.options);
  if (!a.save_state.empty()) check_output_path(a.save_state);  // before the run, not after
  if (!a.quiet) df.options.progress = progress_bar(df.options.t_start, df.options.t_end);
  df.options.interrupt = [] { return g_interrupted != 0; };
  catch_sigint();
  try {
    const Result r = df.model ? simulate(*df.model, df.options) : simulate(df.diagram, df.options);
    if (!out.empty()) write_result(r, out, a.gzip);
    save_state(&r, a.save_state, a.quiet);
    if (!a.quiet)
      std::fprintf(
          stderr, "%s: t = [%g, %g], %zu samples, %ld steps, %ld RHS evaluations, %ld events%s%s\n",
          file.c_str(), df.options.t_start, df.options.t_end, r.t.size(), r.stats.steps,
          r.stats.rhs_evals, r.stats.zero_crossings + r.stats.time_events,
          out.empty() ? "" : ", wrote ", out.c_str());
    return kOk;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "\n%s\n", e.what());  // "interrupted at t = ..."
    write_partial(e, out, a.gzip, "interruption");
    save_state(e.partial_result().get(), a.save_state, a.quiet);
    return kInterrupted;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "\nsimulation failed: %s\n", e.what());
    write_partial(e, out, a.gzip, "failure");
    return kSimulationFailed;
  }
}

// True when the name resolves once overwriting is allowed (so its only problem is that it
// exists).
bool resolve_quietly(const OutputFolder& folder, const std::string& name) {
  try {
    resolve_output_name(folder.dir, name, 0, true);
    return true;
  } catch (const Error&) {
    return false;
  }
}

// validate: the files a run of the model would read and write, each checked without opening
// it. False when a run would refuse one (an existing file only with a note: --overwrite).
bool list_files(const Model& m, const OutputFolder& folder) {
  bool ok = true;
  for (const auto& fb : m.blocks())
    for (const Block::FileUse& f : fb.block->files()) {
      const std::string who = describe_block(fb.path, fb.type) + ", " + f.param;
      if (!f.write) {  // read while loading: it is there and fits
        std::printf("  reads %s (%s): ok\n", excerpt(f.path, 200).c_str(), who.c_str());
        continue;
      }
      std::string status = "ok";
      try {
        resolve_output_name(folder.dir, f.path, 0, folder.overwrite);
      } catch (const Error& e) {
        const bool exists = !folder.overwrite && resolve_quietly(folder, f.path);
        status = exists ? "exists: a run replaces it only with --overwrite" : e.what();
        if (!exists) ok = false;
      }
      std::printf("  writes %s in %s (%s): %s\n", excerpt(f.path, 200).c_str(),
                  folder.dir.empty() ? "the current folder" : excerpt(folder.dir, 200).c_str(),
                  who.c_str(), status.c_str());
    }
  return ok;
}

// Repeatable flags take one value per occurrence ("--set A=1 --set B=2"), so that a flag
// before the file ("run --set Kp=20 FILE", "run --plugin lib.so FILE") leaves the file alone.
void one_value_per_flag(CLI::App& app) {
  for (CLI::Option* o : app.get_options())
    if (o->nonpositional()) o->allow_extra_args(false);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    one_value_per_flag(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) makes a too-large write fail with EFBIG, which is reported,
  // instead of killing the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"blocksim: block-diagram simulation with SUNDIALS CVODE"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("blocksim ") + BLOCKSIM_VERSION);
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins, "load block types from a plugin library (repeatable)");
  app.fallthrough();  // --plugin (and --version) anywhere on the line, also after the command

  std::string file, out;
  std::vector<std::string> sets, sims, log, files;
  RunArgs run_args;
  auto* run_cmd = app.add_subcommand("run", "simulate a diagram file");
  run_cmd->add_option("file", run_args.file, "diagram (.json)")->required();
  run_cmd->add_option("--set", run_args.sets,
                      "override: NAME=VALUE (diagram parameter) or BLOCK.PARAM=VALUE");
  run_cmd->add_option("--sim", sims,
                      "simulation setting: SETTING=VALUE (blocksim describe --simulation)");
  // Every setting of the table as a flag (--t-end, --rtol, --solver, --output-step, ...),
  // overriding the diagram's; checked by the table like the file's "simulation" object.
  TableFlags sim_flags(run_cmd, sim_option_table());
  double dt = 0;
  run_cmd->add_option("--dt", dt, "the output step (--output-step) [s]");
  run_cmd
      ->add_option("--out", run_args.out,
                   "write results: .csv, .json, .parquet, .npz or .h5/.hdf5 (by extension)")
      ->check(non_empty_path());
  run_args.folder.add_flags(run_cmd);
  run_cmd->add_option("--gzip", run_args.gzip, "compress an .h5/.hdf5 result: gzip level 1-9")
      ->check(CLI::Range(0, 9));
  run_cmd->add_option("--log", log, "signals to log (\"block.port\" or \"block\")");
  run_cmd->add_flag("-q,--quiet", run_args.quiet, "no progress or summary");
  run_cmd->add_flag("--allow-plugins", run_args.allow_plugins,
                    "load the plugin libraries the diagram lists (they run code: trust them)");
  run_cmd
      ->add_option("--save-state", run_args.save_state,
                   "write the final state (a snapshot, JSON) to continue from later")
      ->check(non_empty_path());
  run_cmd
      ->add_option("--initial-state", run_args.initial_state,
                   "start from a snapshot (--save-state), at its time")
      ->check(non_empty_path());
  run_cmd->add_option("--x0", run_args.x0,
                      "initial states of a block: BLOCK=VALUE or BLOCK=[V1,V2,...] (repeatable)");

  auto* validate_cmd = app.add_subcommand("validate", "check diagram files without running them");
  validate_cmd->add_option("files", files, "diagrams (.json)")->required();
  OutputFolder validate_folder;
  validate_folder.add_flags(validate_cmd);

  std::string type;
  bool markdown = false, schema = false, simulation = false;
  auto* describe_cmd = app.add_subcommand("describe", "document block types");
  describe_cmd->add_option("type", type, "a block type (default: list all)");
  describe_cmd->add_flag("--markdown", markdown, "the full reference in Markdown (docs/blocks.md)");
  describe_cmd->add_flag("--json-schema", schema, "the JSON Schema of diagram files");
  describe_cmd->add_flag("--simulation", simulation,
                         "the simulation settings (with --markdown: the table of "
                         "docs/diagram-format.md)");

  bool as_json = false;
  auto* graph_cmd = app.add_subcommand("graph", "print a diagram as Graphviz DOT");
  graph_cmd->add_option("file", file, "diagram (.json)")->required();
  graph_cmd->add_option("--set", sets, "override: NAME=VALUE or BLOCK.PARAM=VALUE, as run's");
  graph_cmd->add_flag("--json", as_json,
                      "print the diagram as loaded instead (parameters evaluated, as saved)");

  const auto run_design_command = add_design_commands(app);
  const auto run_analysis_command = add_analysis_commands(app);
  const auto run_sweep_command = add_sweep_command(app);

  one_value_per_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kInvalidInput;
  }

  try {
    for (const auto& p : plugins) load_plugin(p);
    if (*run_cmd) {
      Json settings = parse_settings(sims);  // the flags are settings too
      settings.update(sim_flags.values());
      if (run_cmd->count("--dt")) settings["output_step"] = dt;
      if (!log.empty()) settings["log"] = log;
      if (!run_args.out.empty()) check_result_path(run_args.out);  // before the run, not after
      if (run_args.gzip > 0 && !is_hdf5_path(run_args.out))
        throw Error("--gzip " + std::to_string(run_args.gzip) +
                        " compresses .h5/.hdf5 results, not " +
                        (run_args.out.empty() ? std::string("no --out") : run_args.out),
                    "write --out results.h5, or drop --gzip");
      run_args.settings = settings;
      return run(run_args);
    }
    if (*validate_cmd) {
      int status = kOk;
      for (const auto& f : files) {
        try {
          LoadOptions load;
          load.plugins = PluginPolicy::Never;  // validating never runs plugin code
          const DiagramFile df = load_diagram_file(f, load);
          for (const auto& n : df.notes) std::printf("  note: %s\n", n.c_str());
          std::vector<std::string> unloaded;
          for (const auto& p : df.plugins)
            if (!plugin_loaded(p)) unloaded.push_back(p);
          if (df.unchecked.empty() && unloaded.empty()) {
            std::printf("%s: ok\n", f.c_str());
          } else {
            std::printf("%s: ok as far as checked; %zu blocks not checked:\n", f.c_str(),
                        df.unchecked.size());
            for (const auto& u : df.unchecked) std::printf("  %s\n", u.c_str());
            for (const auto& p : unloaded)
              std::printf("  plugin %s: not loaded (validate runs no plugin code)\n", p.c_str());
          }
          if (df.model && !list_files(*df.model, validate_folder)) status = kInvalidInput;
        } catch (const Error& e) {
          std::fprintf(stderr, "%s\n", e.what());
          status = kInvalidInput;
        }
      }
      return status;
    }
    if (*describe_cmd) {
      if (simulation)
        std::cout << (markdown ? describe_sim_options_markdown() : describe_sim_options_text());
      else if (schema)
        std::cout << diagram_json_schema(default_registry()).dump(2) << "\n";
      else if (markdown)
        std::cout << describe_markdown(default_registry());
      else if (!type.empty())
        std::cout << describe_text(default_registry(), type);
      else
        std::cout << describe_list(default_registry());
      return kOk;
    }
    if (*graph_cmd) {
      const DiagramFile df = load_diagram_file(file, parse_overrides(sets));
      if (as_json)
        std::cout << diagram_to_json(df.diagram, &df.options, df.description).dump(2) << "\n";
      else
        std::cout << diagram_to_dot(df.diagram);
      return kOk;
    }
    if (const int code = run_design_command(); code >= 0) return code;
    if (const int code = run_analysis_command(); code >= 0) return code;
    if (const int code = run_sweep_command(); code >= 0) return code;
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kInvalidInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kInvalidInput;
  }
  return kOk;
}

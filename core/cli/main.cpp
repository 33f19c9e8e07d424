// The blocksim command-line tool.
//   blocksim run FILE [--set NAME=VALUE]... [--sim SETTING=VALUE]... [--t-end T] [--timeout S]
//                     [--out results.csv|.json] [--log SIG]... [--allow-plugins]
//   blocksim validate FILE...
//   blocksim describe [TYPE] [--markdown] [--json-schema] [--simulation]
//   blocksim graph FILE
//   blocksim stepinfo FILE --signal S --final F [--t-step T] [--derivative S] [--json]
//   blocksim identify FILE --signal S --final F [--t-step T] [--dead-time T] [--fit-delay]
//   blocksim deovershoot FILE --reference REF --output S [--output-derivative S] --out NEW.json
// Exit codes: 0 ok, 1 simulation failure (partial results still written), 2 invalid input,
// 130 interrupted by Ctrl-C (SIGINT) during `run` (partial results still written).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "blocksim/control_design.hpp"
#include "blocksim/describe.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/plugin.hpp"
#include "blocksim/simulator.hpp"

namespace {

using namespace blocksim;

constexpr int kOk = 0, kSimulationFailed = 1, kInvalidInput = 2, kInterrupted = 130;

// Set by the SIGINT handler, read by the run's interrupt callback (SimOptions::interrupt).
volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_sigint(int) { g_interrupted = 1; }

// Ctrl-C stops the run cleanly (partial results written). The handler is one-shot
// (SA_RESETHAND): a second Ctrl-C kills the process the default way.
void catch_sigint() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
}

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

void write_partial(const SolverError& e, const std::string& out, const char* before) {
  if (out.empty() || !e.partial_result()) return;
  e.partial_result()->write(out);
  std::fprintf(stderr, "wrote the %zu samples logged before the %s to %s\n",
               e.partial_result()->t.size(), before, out.c_str());
}

// "--sim rtol=1e-9": the value is JSON when it parses as JSON, else a string ("--sim
// solver=adams").
Json parse_settings(const std::vector<std::string>& sims) {
  Json out = Json::object();
  for (const auto& s : sims) {
    const Override o = parse_override(s);
    if (o.target.find('.') != std::string::npos)
      throw ParamError(o.target, "not a simulation setting", "blocksim describe --simulation");
    out[o.target] = o.value;
  }
  return out;
}

// The diagram's settings, then --sim SETTING=VALUE, read and checked by the settings' table
// like the "simulation" object of the file.
int run(const std::string& file, const std::vector<std::string>& sets, const Json& settings,
        const std::string& out, bool quiet, bool allow_plugins) {
  LoadOptions load;
  load.overrides = parse_overrides(sets);
  if (allow_plugins) load.plugins = PluginPolicy::Allow;
  DiagramFile df = load_diagram_file(file, load);
  df.options = sim_options_from_json(settings, df.options);
  check_sim_options(df.options);
  if (!quiet) df.options.progress = progress_bar(df.options.t_start, df.options.t_end);
  df.options.interrupt = [] { return g_interrupted != 0; };
  catch_sigint();
  try {
    const Result r = simulate(df.diagram, df.options);
    if (!out.empty()) r.write(out);
    if (!quiet)
      std::fprintf(
          stderr, "%s: t = [%g, %g], %zu samples, %ld steps, %ld RHS evaluations, %ld events%s%s\n",
          file.c_str(), df.options.t_start, df.options.t_end, r.t.size(), r.stats.steps,
          r.stats.rhs_evals, r.stats.zero_crossings + r.stats.time_events,
          out.empty() ? "" : ", wrote ", out.c_str());
    return kOk;
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "\n%s\n", e.what());  // "interrupted at t = ..."
    write_partial(e, out, "interruption");
    return kInterrupted;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "\nsimulation failed: %s\n", e.what());
    write_partial(e, out, "failure");
    return kSimulationFailed;
  }
}

// --- Control-design commands (core/include/blocksim/control_design.hpp) ---

struct StepArgs {
  std::string file, signal, derivative;
  std::vector<std::string> sets;
  double final_value = 0, initial_value = 0, t_step = 0, dead_time = 0;
  bool has_t_step = false, fit_delay = false, json = false;
};

void add_step_options(CLI::App* cmd, StepArgs& a) {
  cmd->add_option("file", a.file, "diagram (.json)")->required();
  cmd->add_option("--signal", a.signal, "the response (\"block.port\")")->required();
  cmd->add_option("--final", a.final_value, "the value the response should reach")->required();
  cmd->add_option("--initial", a.initial_value, "the value before the step (default 0)");
  cmd->add_option("--t-step", a.t_step,
                  "time of the step (default: the time of the diagram's only Step block, else 0)");
  cmd->add_option("--derivative", a.derivative, "a signal carrying d(signal)/dt: exact peaks");
  cmd->add_option("--set", a.sets, "override: NAME=VALUE or BLOCK.PARAM=VALUE");
  cmd->add_flag("--json", a.json, "print JSON");
}

// The loaded diagram and the metrics' spec; t_step from the only Step block unless given.
StepSpec step_spec(StepArgs& a, const DiagramFile& f) {
  StepSpec spec;
  spec.final_value = a.final_value;
  spec.initial_value = a.initial_value;
  spec.derivative = a.derivative;
  if (!a.has_t_step) {
    const BlockEntry* step = nullptr;
    int steps = 0;
    for (const auto& e : f.diagram.entries())
      if (e.type == "Step") step = (++steps == 1) ? &e : step;
    if (steps == 1 && step->params.contains("time") && step->params["time"].is_number()) {
      a.t_step = step->params["time"].get<double>();
      if (!a.json)
        std::printf("t_step = %g (the time of Step block \"%s\")\n", a.t_step, step->name.c_str());
    }
  }
  spec.t_step = a.t_step;
  return spec;
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

void print_metrics(const char* title, const StepMetrics& m) {
  std::printf("%s\n", title);
  std::printf("  overshoot      %.6g %%  (peak %.10g at t_step + %.10g s)\n", 100 * m.overshoot,
              m.peak, m.t_peak);
  if (m.rise_time >= 0)
    std::printf("  rise time      %.10g s\n", m.rise_time);
  else
    std::printf("  rise time      not reached\n");
  std::printf("  settling 2 %%   %.10g s%s\n", m.settling_2, m.settled_2 ? "" : " (not settled)");
  std::printf("  settling 5 %%   %.10g s%s\n", m.settling_5, m.settled_5 ? "" : " (not settled)");
  std::printf("  undershoot     %.6g %%\n", 100 * m.undershoot);
  std::printf("  steady error   %.6g (at t = %g)\n", m.steady_error, m.t_end);
}

int stepinfo_cmd(StepArgs& a) {
  const DiagramFile f = load_diagram_file(a.file, parse_overrides(a.sets));
  const StepSpec spec = step_spec(a, f);
  try {
    const StepMetrics m = measure_step(f, a.signal, spec);
    if (a.json)
      std::cout << to_json(m).dump(2) << "\n";
    else
      print_metrics((a.signal + ": step " + fmt(spec.initial_value) + " -> " +
                     fmt(spec.final_value) + " at t = " + fmt(spec.t_step))
                        .c_str(),
                    m);
    return kOk;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "simulation failed: %s\n", e.what());
    return kSimulationFailed;
  }
}

int identify_cmd(StepArgs& a) {
  const DiagramFile f = load_diagram_file(a.file, parse_overrides(a.sets));
  const StepSpec spec = step_spec(a, f);
  try {
    Result r;
    const StepMetrics m = measure_step(f, a.signal, spec, &r);
    const SecondOrderModel eq3 = identify_from_overshoot(m.overshoot, m.t_peak, a.dead_time);
    const SecondOrderFit fit = fit_second_order(r.t, r.column(a.signal), spec.final_value,
                                                spec.t_step, a.fit_delay, spec.initial_value);
    if (a.json) {
      std::cout
          << Json({{"metrics", to_json(m)}, {"eq3", to_json(eq3)}, {"fit", to_json(fit)}}).dump(2)
          << "\n";
      return kOk;
    }
    std::printf("%s: overshoot %.6g %%, peak time %.10g s (after the step)\n", a.signal.c_str(),
                100 * m.overshoot, m.t_peak);
    std::printf("eq. (3):        zeta = %.8g, w_n = %.8g rad/s, t_d = %g s\n", eq3.zeta, eq3.w_n,
                eq3.t_d);
    std::printf(
        "least squares:  zeta = %.8g, w_n = %.8g rad/s, t_d = %.6g s  (RMS residual "
        "%.3g over %d samples, %d iterations%s)\n",
        fit.model.zeta, fit.model.w_n, fit.model.t_d, fit.rms, fit.samples, fit.iterations,
        fit.converged ? "" : ", NOT converged");
    return kOk;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "simulation failed: %s\n", e.what());
    return kSimulationFailed;
  }
}

struct DeovershootArgs {
  std::string file, reference, output, out;
  std::vector<std::string> sets;
  DeovershootOptions options;
  double boundary = -1;
  bool json = false;
};

int deovershoot_cmd(DeovershootArgs& a) {
  const DiagramFile f = load_diagram_file(a.file, parse_overrides(a.sets));
  if (a.boundary >= 0) a.options.boundary = a.boundary;
  try {
    DeovershootReport rep;
    const Json doc = deovershoot(f, a.reference, a.output, a.options, &rep);
    std::ofstream os(a.out);
    if (!os || !(os << doc.dump(2) << "\n"))
      throw Error(a.out + ": cannot write", "check that the folder exists");
    if (a.json) {
      std::cout << to_json(rep).dump(2) << "\n";
      return kOk;
    }
    std::printf("%s: %s -> [%s] -> %s, step %g -> %g at t = %g\n", a.file.c_str(),
                rep.reference.c_str(), rep.smc_block.c_str(), rep.loop_input.c_str(),
                rep.step_initial, rep.step_final, rep.t_step);
    std::printf("identified (eq. 3): zeta = %.6g, w_n = %.6g rad/s", rep.model.zeta, rep.model.w_n);
    if (rep.fit)
      std::printf("; least squares: zeta = %.6g, w_n = %.6g rad/s (RMS %.3g)", rep.fit->model.zeta,
                  rep.fit->model.w_n, rep.fit->rms);
    std::printf("\nSMC: lambda = %.6g 1/s, rho = %.6g, boundary = %.6g, tau = %.3g s\n",
                rep.design.lambda, rep.design.rho, rep.design.boundary, rep.design.tau);
    print_metrics("PID alone:", rep.before);
    print_metrics("SMC-PID:", rep.after);
    std::printf("wrote %s\n", a.out.c_str());
    return kOk;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "simulation failed: %s\n", e.what());
    return kSimulationFailed;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"blocksim: block-diagram simulation with SUNDIALS CVODE"};
  app.require_subcommand(1);
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins, "load block types from a plugin library (repeatable)");

  std::string file, out;
  std::vector<std::string> sets, sims, log, files;
  double t_end = 0, timeout = 0;
  bool quiet = false;
  auto* run_cmd = app.add_subcommand("run", "simulate a diagram file");
  run_cmd->add_option("file", file, "diagram (.json)")->required();
  run_cmd->add_option("--set", sets,
                      "override: NAME=VALUE (diagram parameter) or BLOCK.PARAM=VALUE");
  run_cmd->add_option("--sim", sims,
                      "simulation setting: SETTING=VALUE (blocksim describe --simulation)");
  run_cmd->add_option("--t-end", t_end, "final time (overrides the diagram's)");
  run_cmd->add_option("--timeout", timeout,
                      "wall-clock budget in seconds, 0: none (overrides the diagram's)");
  run_cmd->add_option("--out", out, "write results: .csv or .json");
  run_cmd->add_option("--log", log, "signals to log (\"block.port\" or \"block\")");
  run_cmd->add_flag("-q,--quiet", quiet, "no progress or summary");
  bool allow_plugins = false;
  run_cmd->add_flag("--allow-plugins", allow_plugins,
                    "load the plugin libraries the diagram lists (they run code: trust them)");

  auto* validate_cmd = app.add_subcommand("validate", "check diagram files without running them");
  validate_cmd->add_option("files", files, "diagrams (.json)")->required();

  std::string type;
  bool markdown = false, schema = false, simulation = false;
  auto* describe_cmd = app.add_subcommand("describe", "document block types");
  describe_cmd->add_option("type", type, "a block type (default: list all)");
  describe_cmd->add_flag("--markdown", markdown, "the full reference in Markdown (docs/blocks.md)");
  describe_cmd->add_flag("--json-schema", schema, "the JSON Schema of diagram files");
  describe_cmd->add_flag("--simulation", simulation,
                         "the simulation settings (with --markdown: the table of "
                         "docs/diagram-format.md)");

  auto* graph_cmd = app.add_subcommand("graph", "print a diagram as Graphviz DOT");
  graph_cmd->add_option("file", file, "diagram (.json)")->required();

  StepArgs step_args, identify_args;
  auto* stepinfo = app.add_subcommand("stepinfo", "step-response metrics of a signal");
  add_step_options(stepinfo, step_args);
  auto* identify = app.add_subcommand("identify", "second-order model of a step response");
  add_step_options(identify, identify_args);
  identify->add_option("--dead-time", identify_args.dead_time, "dead time for eq. (3) [s]");
  identify->add_flag("--fit-delay", identify_args.fit_delay, "fit the dead time too");
  DeovershootArgs deo;
  auto* deovershoot_sub =
      app.add_subcommand("deovershoot", "cascade an SMC in front of a PID loop (no overshoot)");
  deovershoot_sub->add_option("file", deo.file, "diagram (.json)")->required();
  deovershoot_sub->add_option("--reference", deo.reference, "the loop's Step block")->required();
  deovershoot_sub->add_option("--output", deo.output, "the loop's output signal")->required();
  deovershoot_sub->add_option("--output-derivative", deo.options.output_derivative,
                              "a signal carrying the output's derivative (else filtered)");
  deovershoot_sub->add_option("--loop-input", deo.options.loop_input,
                              "the loop's reference input (default: the one the Step drives)");
  deovershoot_sub->add_option("--settling-ratio", deo.options.settling_ratio,
                              "target settling time / the PID's (default 0.8)");
  deovershoot_sub->add_option("--disturbance-fraction", deo.options.disturbance_fraction,
                              "bound on the unknown input / the step (default 1; rho = 1.1 x)");
  deovershoot_sub->add_option("--boundary", deo.boundary, "boundary layer width (default auto)");
  deovershoot_sub->add_option("--out", deo.out, "the new diagram (.json)")->required();
  deovershoot_sub->add_option("--set", deo.sets, "override: NAME=VALUE or BLOCK.PARAM=VALUE");
  deovershoot_sub->add_flag("--json", deo.json, "print the report as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kInvalidInput;
  }

  try {
    for (const auto& p : plugins) load_plugin(p);
    if (*run_cmd) {
      Json settings = parse_settings(sims);  // the shortcuts are settings too
      if (run_cmd->count("--t-end")) settings["t_end"] = t_end;
      if (run_cmd->count("--timeout")) settings["timeout"] = timeout;
      if (!log.empty()) settings["log"] = log;
      return run(file, sets, settings, out, quiet, allow_plugins);
    }
    if (*validate_cmd) {
      int status = kOk;
      for (const auto& f : files) {
        try {
          LoadOptions load;
          load.plugins = PluginPolicy::Never;  // validating never runs plugin code
          const DiagramFile df = load_diagram_file(f, load);
          if (df.unchecked.empty()) {
            std::printf("%s: ok\n", f.c_str());
          } else {
            std::printf("%s: ok as far as checked; %zu blocks not checked:\n", f.c_str(),
                        df.unchecked.size());
            for (const auto& u : df.unchecked) std::printf("  %s\n", u.c_str());
          }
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
      std::cout << diagram_to_dot(load_diagram_file(file).diagram);
      return kOk;
    }
    step_args.has_t_step = stepinfo->count("--t-step") > 0;
    identify_args.has_t_step = identify->count("--t-step") > 0;
    if (*stepinfo) return stepinfo_cmd(step_args);
    if (*identify) return identify_cmd(identify_args);
    if (*deovershoot_sub) return deovershoot_cmd(deo);
  } catch (const Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kInvalidInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kInvalidInput;
  }
  return kOk;
}

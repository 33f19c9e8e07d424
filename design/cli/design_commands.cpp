// The design tools' CLI commands (design/include/blocksim/design/):
//   blocksim stepinfo FILE --signal S --final F [stepinfo options] [--set ...] [--json]
//   blocksim identify FILE --signal S --final F [stepinfo and identify options] [--json]
//   blocksim deovershoot FILE --reference REF --output S --out NEW.json [deovershoot options]
// Their option flags come from the options tables (StepSpec, IdentifyOptions,
// DeovershootOptions), as do the Python keyword arguments and the lists in docs/design-tools.md.
#include "design_commands.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "blocksim/design/deovershoot.hpp"
#include "blocksim/design/options.hpp"
#include "blocksim/design/second_order.hpp"
#include "blocksim/design/step_metrics.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "table_flags.hpp"

namespace blocksim {
namespace {

constexpr int kOk = 0, kSimulationFailed = 1;

struct Common {
  std::string file;
  std::vector<std::string> sets;
  bool json = false;
};

void add_common(CLI::App* cmd, Common& c) {
  cmd->add_option("file", c.file, "diagram (.json)")->required();
  cmd->add_option("--set", c.sets, "override: NAME=VALUE or BLOCK.PARAM=VALUE");
}

DiagramFile load(const Common& c) {
  std::vector<Override> overrides;
  for (const auto& s : c.sets) overrides.push_back(parse_override(s));
  return load_diagram_file(c.file, overrides);
}

struct StepArgs {
  Common common;
  std::string signal;
  std::unique_ptr<TableFlags> spec, identify;
};

void add_step_options(CLI::App* cmd, StepArgs& a) {
  add_common(cmd, a.common);
  cmd->add_option("--signal", a.signal, "the response (\"block.port\")")->required();
  a.spec = std::make_unique<TableFlags>(cmd, StepSpec::table());
  cmd->get_option("--t-step")
      ->description(
          "time of the step [s] (default: the time of the diagram's only Step block, else 0)");
  cmd->add_flag("--json", a.common.json, "print JSON");
}

// The metrics' spec; t_step from the diagram's only Step block unless given.
StepSpec step_spec(const StepArgs& a, const DiagramFile& f) {
  StepSpec spec = StepSpec::table().parse(a.spec->values());
  if (!a.spec->given("t_step")) {
    if (const BlockEntry* step = only_step_block(f.diagram)) {
      spec.t_step = step->params["time"].get<double>();
      if (!a.common.json)
        std::printf("t_step = %g (the time of Step block \"%s\")\n", spec.t_step,
                    step->name.c_str());
    }
  }
  return spec;
}

std::string fmt(double x) {
  if (std::isnan(x)) return "nan";  // printf would say "-nan" for some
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

// Runs `body`; a failed simulation is exit code 1 (other errors reach main: 2).
template <class F>
int simulating(F body) {
  try {
    return body();
  } catch (const SolverError& e) {
    std::fprintf(stderr, "simulation failed: %s\n", e.what());
    return kSimulationFailed;
  }
}

int stepinfo_cmd(const StepArgs& a) {
  const DiagramFile f = load(a.common);
  const StepSpec spec = step_spec(a, f);
  return simulating([&] {
    const StepMetrics m = measure_step(f, a.signal, spec);
    if (a.common.json)
      std::cout << to_json(m).dump(2) << "\n";
    else
      print_metrics((a.signal + ": step " + fmt(spec.initial_value) + " -> " +
                     fmt(spec.final_value) + " at t = " + fmt(spec.t_step))
                        .c_str(),
                    m);
    return kOk;
  });
}

int identify_cmd(const StepArgs& a) {
  const DiagramFile f = load(a.common);
  const StepSpec spec = step_spec(a, f);
  const IdentifyOptions io = IdentifyOptions::table().parse(a.identify->values());
  return simulating([&] {
    const Identification id = identify(f.diagram, f.options, a.signal, spec, io);
    const StepMetrics& m = id.metrics;
    const SecondOrderModel& eq3 = id.eq3;
    const SecondOrderFit& fit = id.fit;
    if (a.common.json) {
      std::cout << to_json(id).dump(2) << "\n";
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
  });
}

struct DeovershootArgs {
  Common common;
  std::string reference, output, out;
  std::unique_ptr<TableFlags> options;
};

int deovershoot_cmd(const DeovershootArgs& a) {
  const DiagramFile f = load(a.common);
  const DeovershootOptions o = DeovershootOptions::table().parse(a.options->values());
  return simulating([&] {
    DeovershootReport rep;
    const Json doc = diagram_file_to_json(deovershoot(f, a.reference, a.output, o, &rep));
    write_text_file(a.out, doc.dump(2) + "\n");
    if (a.common.json) {
      std::cout << to_json(rep).dump(2) << "\n";
      return kOk;
    }
    std::printf("%s: %s -> [%s] -> %s, step %g -> %g at t = %g\n", a.common.file.c_str(),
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
  });
}

}  // namespace

std::function<int()> add_design_commands(CLI::App& app) {
  auto step = std::make_shared<StepArgs>();
  auto ident = std::make_shared<StepArgs>();
  auto deo = std::make_shared<DeovershootArgs>();
  CLI::App* stepinfo = app.add_subcommand("stepinfo", "step-response metrics of a signal");
  add_step_options(stepinfo, *step);
  CLI::App* identify = app.add_subcommand("identify", "second-order model of a step response");
  add_step_options(identify, *ident);
  ident->identify = std::make_unique<TableFlags>(identify, IdentifyOptions::table());
  CLI::App* deovershoot_sub =
      app.add_subcommand("deovershoot", "cascade an SMC in front of a PID loop (no overshoot)");
  add_common(deovershoot_sub, deo->common);
  deovershoot_sub->add_option("--reference", deo->reference, "the loop's Step block")->required();
  deovershoot_sub->add_option("--output", deo->output, "the loop's output signal")->required();
  deovershoot_sub->add_option("--out", deo->out, "the new diagram (.json)")->required();
  deo->options = std::make_unique<TableFlags>(deovershoot_sub, DeovershootOptions::table());
  deovershoot_sub->add_flag("--json", deo->common.json, "print the report as JSON");
  return [=]() -> int {
    if (*stepinfo) return stepinfo_cmd(*step);
    if (*identify) return identify_cmd(*ident);
    if (*deovershoot_sub) return deovershoot_cmd(*deo);
    return -1;
  };
}

}  // namespace blocksim

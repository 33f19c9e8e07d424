#include "blocksim/design/deovershoot.hpp"

#include <algorithm>
#include <cmath>

#include "blocksim/errors.hpp"
#include "common.hpp"

namespace blocksim {
namespace {

using design_detail::num;
using design_detail::unique_name;

double number_param(const BlockEntry& e, const char* name) {
  const Json& v = e.params.at(name);
  if (v.is_number()) return v.get<double>();
  throw ParamError(name, "of block \"" + e.name + "\" must be a finite number");
}

}  // namespace

const ParamTable<DeovershootOptions>& DeovershootOptions::table() {
  using O = DeovershootOptions;
  static const auto t =
      ParamTable<O>()
          .string("output_derivative", &O::output_derivative,
                  "a signal carrying the output's derivative: the SMC's y_dot and the peak's "
                  "zero (else the SMC's filtered derivative and the refined sampled peak)")
          .string("loop_input", &O::loop_input,
                  "the loop's reference input (default: the one input the Step drives)")
          .string("smc_name", &O::smc_name, "name of the SMC block (made unique when taken)")
          .number("dead_time", &O::dead_time, "s", "subtracted from the peak time in eq. (3)")
          .number("settling_ratio", &O::settling_ratio, "",
                  "target 2 % settling time of the sliding dynamics / the PID loop's",
                  check::positive())
          .number("disturbance_fraction", &O::disturbance_fraction, "",
                  "bound V on the unknown input / the step; rho = 1.1 V", check::nonnegative())
          .number("boundary", &O::boundary, "",
                  "boundary layer width in S (0: the ideal sign; auto: boundary_fraction * "
                  "lambda * abs(step))",
                  check::automatic(check::nonnegative()))
          .number("boundary_fraction", &O::boundary_fraction, "",
                  "error bound in the layer / the step, when boundary is auto", check::positive())
          .boolean("fit", &O::fit, "also fit (zeta, w_n) by least squares, for the report");
  return t;
}

Json to_json(const DeovershootReport& r) {
  Json j = {{"reference", r.reference},
            {"loop_input", r.loop_input},
            {"output", r.output},
            {"output_derivative", r.output_derivative},
            {"smc_block", r.smc_block},
            {"step", {{"initial", r.step_initial}, {"final", r.step_final}, {"time", r.t_step}}},
            {"before", to_json(r.before)},
            {"after", to_json(r.after)},
            {"model", to_json(r.model)},
            {"design", to_json(r.design)}};
  j["fit"] = r.fit ? to_json(*r.fit) : Json(nullptr);
  return j;
}

// --- deovershoot ---

DiagramFile deovershoot(const DiagramFile& f, const std::string& reference_block,
                        const std::string& output_signal, const DeovershootOptions& o,
                        DeovershootReport* report) {
  const Diagram& dg = f.diagram;
  const BlockEntry& ref = dg.entry(reference_block);
  if (ref.type != "Step")
    throw ParamError(
        "reference", "block \"" + reference_block + "\" is a " + ref.type + ", not a Step",
        "deovershoot needs the loop's step reference: its final - initial is the step");
  DeovershootOptions::table().check(o);  // options set from C++ too
  const bool auto_boundary = o.boundary == kAutomatic;
  if (!is_valid_block_name(o.smc_name))
    throw ParamError("smc_name", "\"" + o.smc_name + "\" is not a valid block name",
                     "letters, digits and _, not starting with a digit");

  DeovershootReport rep;
  rep.reference = reference_block;
  rep.step_initial = number_param(ref, "initial");
  rep.step_final = number_param(ref, "final");
  rep.t_step = number_param(ref, "time");
  const double size = std::fabs(rep.step_final - rep.step_initial);
  if (!(size > 0)) throw ParamError("reference", "the Step \"" + reference_block + "\" is flat");
  rep.output = dg.port_name(dg.output_ref(output_signal), true);
  if (!o.output_derivative.empty())
    rep.output_derivative = dg.port_name(dg.output_ref(o.output_derivative), true);

  // The inputs the reference drives; one of them is the loop's reference input.
  const std::string ref_out = dg.port_name({reference_block, 0}, true);
  std::vector<std::string> driven;
  for (const auto& c : dg.connections())
    if (c.from.block == reference_block) driven.push_back(dg.port_name(c.to, false));
  auto list = [&] {
    std::string s;
    for (const auto& x : driven) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? std::string("none") : s;
  };
  if (!o.loop_input.empty()) {
    rep.loop_input = dg.port_name(dg.input_ref(o.loop_input), false);
    if (std::find(driven.begin(), driven.end(), rep.loop_input) == driven.end())
      throw ParamError("loop_input",
                       "\"" + rep.loop_input + "\" is not driven by \"" + ref_out + "\"",
                       "it drives: " + list());
  } else if (driven.size() == 1) {
    rep.loop_input = driven[0];
  } else {
    throw ParamError("loop_input",
                     "the reference \"" + ref_out + "\" drives " + std::to_string(driven.size()) +
                         " inputs (" + list() + ")",
                     "name the PID loop's reference input");
  }

  // 1. The PID loop alone.
  StepSpec spec;
  spec.final_value = rep.step_final;
  spec.initial_value = rep.step_initial;
  spec.t_step = rep.t_step;
  spec.derivative = rep.output_derivative;
  Result before_run;
  rep.before = measure_step(f, rep.output, spec, &before_run);

  // 2. Eq. (3), and the least-squares fit as a check.
  if (!(rep.before.overshoot > 0))
    throw ParamError(
        "output",
        "the step response of \"" + rep.output + "\" does not overshoot " + num(rep.step_final),
        "nothing to remove: deovershoot is for loops that overshoot");
  rep.model = identify_from_overshoot(rep.before.overshoot, rep.before.t_peak, o.dead_time);
  if (o.fit) {
    try {
      rep.fit = fit_second_order(before_run.t, before_run.column(rep.output), rep.step_final,
                                 rep.t_step, o.dead_time > 0, rep.step_initial);
    } catch (const ParamError&) {
      rep.fit.reset();  // too few samples or a response the model cannot take: report none
    }
  }

  // 3. The SMC.
  const double t_s = o.settling_ratio * rep.before.settling_2;
  if (!(t_s > 0))
    throw ParamError("output", "the PID loop's 2 % settling time is 0",
                     "the response never leaves the band after the step");
  const double lambda = std::log(50.0) / t_s;
  const double boundary = auto_boundary ? o.boundary_fraction * lambda * size : o.boundary;
  rep.design = design_smc(rep.model, t_s, o.disturbance_fraction * size, boundary);

  // 4. The new diagram: a copy of the loop, rebuilt in the same order (so that it simulates as
  // the loop does), with ref -> smc -> loop input instead of ref -> loop input.
  rep.smc_block = unique_name(dg, o.smc_name);
  const PortRef loop_in = dg.input_ref(rep.loop_input);
  DiagramFile g;
  for (const auto& e : dg.entries()) {
    if (e.subsystem)
      g.diagram.add_subsystem(e.name, *e.subsystem);
    else if (e.params.is_null())  // added as an object (a Python block): shared as it is
      g.diagram.add_block(e.name, e.block, e.type);
    else  // re-created from its canonical parameters, so that it can be saved
      g.diagram.add(e.type, e.name, e.params);
  }
  g.diagram.add("SlidingModeController", rep.smc_block, rep.design.params);
  const PortRef smc_u = g.diagram.output_ref(rep.smc_block + ".u");
  for (const auto& c : dg.connections()) {
    const bool moved = c.to.block == loop_in.block && c.to.port == loop_in.port;
    g.diagram.connect(moved ? smc_u : c.from, c.to);
  }
  g.diagram.connect(ref_out, rep.smc_block + ".y_ref");
  g.diagram.connect(rep.output, rep.smc_block + ".y");
  if (!rep.output_derivative.empty())
    g.diagram.connect(rep.output_derivative, rep.smc_block + ".y_dot");
  g.options = f.options;
  if (!g.options.log.empty()) g.options.log.push_back(rep.smc_block + ".u");
  g.description = "SMC-PID (deovershoot)" + (f.description.empty() ? "" : ": " + f.description);
  g.parameters = f.parameters;
  g.plugins = f.plugins;
  g.metadata = f.metadata.is_object() ? f.metadata : Json::object();
  g.metadata["deovershoot"] = {{"reference", rep.reference},    {"loop_input", rep.loop_input},
                               {"output", rep.output},          {"model", to_json(rep.model)},
                               {"design", to_json(rep.design)}, {"before", to_json(rep.before)}};

  // 5. The cascade, measured the same way.
  rep.after = measure_step(g.diagram, g.options, rep.output, spec);
  g.metadata["deovershoot"]["after"] = to_json(rep.after);
  if (report) *report = std::move(rep);
  return g;
}

Json diagram_file_to_json(const DiagramFile& f) {
  Json doc = diagram_to_json(f.diagram, &f.options, f.description);
  if (!f.plugins.empty()) doc["plugins"] = f.plugins;
  if (!f.metadata.is_null()) doc["metadata"] = f.metadata;
  return doc;
}

}  // namespace blocksim

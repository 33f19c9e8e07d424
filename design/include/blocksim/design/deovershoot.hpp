// deovershoot (the paper's Remark 1): any PID loop with a Step reference gets the SMC of eq. (12)
// cascaded in front of it, designed from its own measured step response (docs/design-tools.md
// section 4). Works on any diagram: the new diagram is a copy of the given one (sharing its
// blocks, C++ plugin and Python blocks included) with the SMC added and one connection moved.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "blocksim/design/second_order.hpp"
#include "blocksim/design/smc_design.hpp"
#include "blocksim/design/step_metrics.hpp"
#include "blocksim/diagram_file.hpp"
#include "blocksim/params.hpp"

namespace blocksim {

// table() drives the CLI flags (--output-derivative, ...), the Python keyword arguments of
// blocksim.deovershoot and the list in docs/design-tools.md.
struct DeovershootOptions {
  // A signal carrying the output's derivative: it feeds the SMC's y_dot and StepInfo's u_dot.
  // Empty: the SMC uses its filtered derivative, the metrics the refined sampled peak.
  std::string output_derivative;
  // The input the reference drives that is the PID loop's reference ("pid.r"); empty: the only
  // input the reference block drives.
  std::string loop_input;
  std::string smc_name = "smc";  // made unique ("smc_2", ...) when taken
  double dead_time = 0;          // subtracted from the peak time in eq. (3)
  // Target 2 % settling time of the sliding dynamics as a fraction of the PID loop's measured
  // one: lambda = ln(50) / (settling_ratio * settling_2(PID)). Below 1 leaves room for the
  // reaching phase, so that the cascade is no slower than the PID loop alone.
  double settling_ratio = 0.8;
  // V = disturbance_fraction * |step|, rho = 1.1 V. rho of the order of the step lets the SMC's
  // output start with the same kick as the step itself (u = y + rho outside the layer).
  double disturbance_fraction = 1.0;
  // Boundary layer width in S; kAutomatic ("auto", the default): boundary_fraction * lambda *
  // |step|, so that the error bound in the layer (boundary / lambda) is boundary_fraction of the
  // step.
  double boundary = kAutomatic;
  double boundary_fraction = 0.005;
  bool fit = true;  // also fit (zeta, w_n) by least squares on the response (for the report)
  static const ParamTable<DeovershootOptions>& table();
};

struct DeovershootReport {
  std::string reference, loop_input, output, output_derivative, smc_block;
  double step_initial = 0, step_final = 1, t_step = 0;
  StepMetrics before, after;  // the PID loop alone, and with the SMC
  SecondOrderModel model;     // eq. (3) from `before`
  std::optional<SecondOrderFit> fit;
  SmcDesign design;
};
Json to_json(const DeovershootReport& r);

// Simulates the loop's step response (the reference block must be a Step; its final - initial
// is the step), measures it (measure_step), identifies (zeta, w_n) by eq. (3), designs the
// SlidingModeController (design_smc with the options above) and returns the new diagram: a copy
// of f in which the SMC sits between the reference and the loop's reference input: ref ->
// smc.y_ref, output -> smc.y (and output_derivative -> smc.y_dot), smc.u -> the loop input; its
// metadata records the design under "deovershoot". The new diagram is simulated and measured
// too; both sets of metrics go to `report` when given. Throws DiagramError/ParamError for bad
// names or options, ParamError when the loop does not overshoot, SolverError when a run fails.
DiagramFile deovershoot(const DiagramFile& f, const std::string& reference_block,
                        const std::string& output_signal, const DeovershootOptions& o = {},
                        DeovershootReport* report = nullptr);

// The diagram file as JSON (diagram_to_json plus its plugins and metadata). Throws DiagramError
// for a diagram with blocks added as objects (Python blocks): those cannot be saved.
Json diagram_file_to_json(const DiagramFile& f);

}  // namespace blocksim

// Step metrics of any diagram's signal, measured during a run by a StepInfo block added to a
// copy of the diagram (C++ plugin blocks and Python blocks included: the copy shares them).
//
// Peaks. With `derivative` (a signal carrying d(signal)/dt) StepInfo locates the extremes as
// zeros of it. Without one, the run also records the signal at every accepted solver step; when
// the largest sample (or, for an undershoot, the smallest) is inside the run, a second run of the
// same diagram with the same solver settings (hence the same steps) asks the engine for its dense
// output at 65 times between that sample's neighbours, and a parabola through the three best of
// those gives the extreme: exact to solver tolerance, like the derivative (docs/design-tools.md,
// section 1). Rise and settling times are root-found by StepInfo in either case.
#pragma once

#include <string>
#include <vector>

#include "blocksim/diagram_file.hpp"
#include "blocksim/params.hpp"
#include "blocksim/result.hpp"
#include "blocksim/simulator.hpp"

namespace blocksim {

// What StepInfo measures (see blocks/include/blocksim/blocks/step_info.hpp for the definitions),
// read at the last sample of a run, plus whether the response ended inside each band.
struct StepMetrics {
  double overshoot = 0;   // fraction of |final - initial|
  double peak = 0;        // value of the peak
  double t_peak = 0;      // from t_step
  double rise_time = -1;  // -1: the upper level was never reached
  double settling_2 = 0;  // from t_step; t_end - t_step when not settled
  double settling_5 = 0;
  double undershoot = 0;
  double steady_error = 0;  // final - y(t_end)
  bool settled_2 = false;   // |steady_error| <= band_2 |final - initial| at the end
  bool settled_5 = false;
  double final_value = 0, initial_value = 0, t_step = 0, t_end = 0;
  int runs = 0;  // simulations it took: 1, or 2 when a sampled extreme was refined
};
Json to_json(const StepMetrics& m);

// The options of stepinfo; table() drives the CLI flags (--final, --t-step, ...), the Python
// keyword arguments of blocksim.stepinfo and the list in docs/design-tools.md.
struct StepSpec {
  double final_value = 1;  // the value the response should reach (StepInfo's `final`)
  double initial_value = 0;
  double t_step = 0;
  std::string derivative;  // a signal carrying d(signal)/dt ("": none)
  double band_2 = 0.02, band_5 = 0.05, rise_low = 0.1, rise_high = 0.9;
  static const ParamTable<StepSpec>& table();
};

// Step measurement split for repeated runs (ensembles): attach StepInfo blocks to a diagram
// once, compile it (perhaps again with other parameters), then measure any number of models,
// concurrently if need be.
class StepProbe {
 public:
  // Adds a StepInfo block on each signal (and `spec.derivative` on its u_dot; without one, a
  // sampler of the signal) to `diagram`. Throws DiagramError for unknown signals, ParamError for
  // bad specs.
  StepProbe(Diagram& diagram, const std::vector<std::string>& signals, const StepSpec& spec);
  // Runs `model` (compiled from the diagram after the probe was attached) once, or twice to
  // refine sampled extremes, and returns the metrics of each signal. The signals and the StepInfo
  // blocks are added to options.log when it is not empty; the first run's Result goes to
  // `result` when given. Throws SolverError when a run fails.
  std::vector<StepMetrics> measure(const Model& model, const SimOptions& options,
                                   Result* result = nullptr) const;

 private:
  struct Probe {
    std::string signal, info, sampler;  // sampler: "" with a derivative
  };
  std::vector<Probe> probes_;
  StepSpec spec_;
};

// Simulates a copy of `diagram` with a StepProbe on `signal` and returns its metrics. `signal`
// is also logged (when options.log is not empty); the first run's Result goes to `result` when
// given. Throws DiagramError for unknown signals, ParamError for bad specs, SolverError when a
// run fails.
StepMetrics measure_step(const Diagram& diagram, const SimOptions& options,
                         const std::string& signal, const StepSpec& spec, Result* result = nullptr);
StepMetrics measure_step(const DiagramFile& f, const std::string& signal, const StepSpec& spec,
                         Result* result = nullptr);

}  // namespace blocksim

// What a run logs (internal to the simulator): the signals selected by SimOptions::log, the
// output grid (output_times or output_step), every-step and event logging, the max_samples cap,
// and the rows still salvageable from the dense output after a failure. Rows go straight into
// the Result, which becomes the partial result when the run fails.
#pragma once

#include <cstddef>
#include <vector>

#include "blocksim/result.hpp"
#include "blocksim/sim_options.hpp"
#include "cvode_integrator.hpp"
#include "model_eval.hpp"

namespace blocksim::sim {

class OutputLog {
 public:
  // Throws DiagramError for a name in options.log that is no signal or block.
  OutputLog(ModelEval& ev, const SimOptions& opt, Result& result);

  // True when every internal step is logged (no grid, or log_steps).
  bool every_step() const { return every_step_; }
  // The next grid point not yet logged, or kInfinity.
  double next_grid_time() const { return next_ < grid_.size() ? grid_[next_] : kInfinity; }

  // One row: the current signals at time t. Throws SolverError beyond max_samples.
  void record(double t);
  // Logs at the current instant if it is a grid point, or for every-step logging.
  void log_now(double t);
  // Logs the grid points in (t_prev, t_new) from the dense output of the step just taken.
  void log_inside_step(const CvodeIntegrator& integ, double t_new);
  // After a failed call at t: logs what the dense output of the last good internal step still
  // holds. Leaves the noted non-finite cause as it was.
  void salvage(const CvodeIntegrator& integ, double t);
  // SimOptions::log_final's signals at the current point (outputs evaluated), into
  // Result::final_values.
  void record_final(double t);

 private:
  struct Logged {
    int offset;
    int width;
  };
  // The signals `names` select (a block: all its outputs), each once; throws DiagramError for
  // a name that is neither signal nor block.
  std::vector<const SignalInfo*> resolve(const std::vector<std::string>& names) const;
  void add(const SignalInfo& s);  // each signal once (resolve's, or every signal of the model)
  void setup_grid();

  ModelEval& ev_;
  const SimOptions& opt_;
  Result& result_;
  std::vector<Logged> logged_;
  std::vector<const SignalInfo*> finals_;
  std::vector<double> grid_;
  std::size_t next_ = 0;
  bool every_step_ = false;
};

}  // namespace blocksim::sim

// One run of a model (internal): the ODE for CVODE and the main loop (simulator.cpp), its start
// and snapshots (run_state.cpp), linearisation at its current point (linearize.cpp,
// linearize_sampled.cpp).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/jacobian.hpp"
#include "blocksim/linearize.hpp"
#include "blocksim/result.hpp"
#include "blocksim/sim_options.hpp"
#include "blocksim/snapshot.hpp"
#include "cvode_integrator.hpp"
#include "event_instant.hpp"
#include "jacobian.hpp"
#include "model_eval.hpp"
#include "output_log.hpp"
#include "run_guards.hpp"
#include "zeno_guard.hpp"

namespace blocksim::sim {

// What every entry point checks before a run: the snapshot fits the model (first: the most
// telling error when a snapshot is used with the wrong diagram), every setting, and that the
// model's algebraic loops are allowed.
void check_request(const Model& m, const SimOptions& options);

// One element of an analysis signal (linearize, trim).
struct AnalysisPoint {
  int offset;
  std::string name;  // "block.port" or "block.port[k]"
};
// The elements of signals by name; DiagramError "WHAT "name" is no signal" with a "did you
// mean" for unknown ones (linearize.cpp).
std::vector<AnalysisPoint> analysis_points(const Model& m, const std::vector<std::string>& names,
                                           const std::string& what);

// One run of a model: the ODE for CVODE and the main loop. Evaluation (ModelEval), logging
// (OutputLog), the procedure at an event instant (EventInstant) and the guards (run_guards.hpp)
// live in their own files.
class Run final : public OdeSystem {
 public:
  Run(const Model& m, const SimOptions& o)
      : opt_(o),
        ev_(m),
        stop_(opt_),
        guards_(opt_),
        zeno_(m, opt_),
        log_(ev_, opt_, result_),
        instant_(ev_, opt_, result_) {
    ev_.frame.options = &opt_;
  }

  Result run();
  // After run(): df/dx where the run ended, assembled and by central differences
  // (linearize.cpp).
  JacobianAt jacobian_here();
  // The start instant alone, as a run starts, without integrating.
  void start_only() {
    load_initial_state();
    begin(opt_.t_start);
  }
  // After run() or start_only(): the linear model there (blocksim/linearize.hpp; linearize.cpp).
  LinearModel linear_model_here(const std::vector<std::string>& inputs,
                                const std::vector<std::string>& outputs,
                                const LinearizeOptions& how);
  // The continuous model between signal elements, with the signals at `opened` cut and every
  // discrete state held (linearize.cpp).
  LinearModel continuous_model_here(std::vector<AnalysisPoint> in, std::vector<AnalysisPoint> out,
                                    const std::vector<int>& opened, int pade_order);
  // The model of a diagram with sample-time blocks, or at a sample time (linearize_sampled.cpp):
  // the continuous model with the sampled blocks' outputs opened, their updates, connected.
  LinearModel sampled_model_here(const std::vector<AnalysisPoint>& in,
                                 const std::vector<AnalysisPoint>& out,
                                 const std::vector<int>& opened, const LinearizeOptions& how);
  // Before start_only(): these signal elements (offsets) are held at these values, whatever
  // their drivers compute (trim's free inputs).
  void hold(std::vector<std::pair<int, double>> values) { ev_.hold(std::move(values)); }
  // After start_only(): what the driver of signal element `offset` computes from its states and
  // inputs at the current point (a held signal's driver, before the hold), and the element's
  // value as its readers see it (run_state.cpp).
  double driver_output(int offset);
  double signal_here(int offset) const { return ev_.signals[offset]; }
  // After start_only(): dx/dt at the current point (run_state.cpp).
  std::vector<double> derivatives_here();
  // The complete state at the current point (a snapshot).
  Snapshot snapshot_here() const { return capture(); }

  // --- OdeSystem ---
  int rhs(double t, const double* x, double* dx) override {
    // A negative return makes CVODE give up at once; loop() throws.
    if (stop_.in_rhs(t)) return -1;
    ev_.set_frame(t, x);
    if (!ev_.eval_rhs_outputs()) return 1;
    if (ev_.model().num_states() == 0) {
      dx[0] = 0.0;
      return 0;
    }
    return ev_.eval_derivatives(dx);
  }

  int jacobian(double t, const double* x, const double* fx, double* values) override {
    if (stop_.in_rhs(t)) return -1;
    return jac_->evaluate(t, x, fx, values);
  }

  int roots(double t, const double* x, double* g) override {
    ev_.set_frame(t, x);
    if (!ev_.eval_root_outputs()) return 1;
    ev_.eval_zero_crossings(g);
    return 0;
  }

 private:
  // SimOptions::log_final's signals at the last accepted point (an interruption from inside
  // the right-hand side leaves the frame at a trial point).
  void record_final() {
    ev_.set_frame(t_, ev_.x.data());
    log_.record_final(t_);
  }
  void run_step_hooks() {
    const Model& m = ev_.model();
    for (int b : m.hook_blocks())
      ev_.guarded(b, [&] { m.blocks()[b].block->on_step_accepted(ev_.context(b), ev_.work(b)); });
  }
  // The start and the snapshot of a run (run_state.cpp).
  void load_initial_state();
  void begin(double t0);
  void restore(const Snapshot& snap);
  void apply_x0();
  Snapshot capture() const;
  void start_integrator(double t0);
  void choose_linear_solver(const Model& m, IntegratorSettings& is);
  void loop();

  SimOptions opt_;
  Result result_;
  ModelEval ev_;
  StopPoll stop_;
  EventGuards guards_;
  ZenoGuard zeno_;
  OutputLog log_;
  EventInstant instant_;
  std::unique_ptr<JacobianAssembler> jac_;  // before integ_, which points at its pattern
  std::unique_ptr<CvodeIntegrator> integ_;
  long steps_ = 0;  // internal steps at the previous return
  double t_ = 0.0;  // the last accepted point, where everything is consistent (a snapshot's)
};

}  // namespace blocksim::sim

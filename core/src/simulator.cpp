#include "blocksim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "run.hpp"

namespace blocksim {
namespace sim {

// The Newton matrix: the structure comes from the assembler whatever the Jacobian method (it
// also gives the band). Auto: dense when small or well filled (dense LU is then fastest); band
// when the band is nearly all structural (4x the pattern at most: chains, loops side by side);
// sparse (KLU) otherwise. CVODE's own difference quotients cannot fill a sparse matrix: with
// them auto falls back to band or dense.
void Run::choose_linear_solver(const Model& m, IntegratorSettings& is) {
  const int n = m.num_states();
  result_.linear_solver = "dense";
  result_.jacobian = "difference quotients (CVODE, one right-hand side per state)";
  if (n == 0) return;  // the dummy state
  jac_ = std::make_unique<JacobianAssembler>(ev_, opt_.rtol, opt_.atol);
  const CscPattern& p = jac_->pattern();
  const bool assembled = opt_.jacobian == JacobianMethod::Assembled;
  const JacobianBand band = band_of(p);
  const double nnz = p.nnz(), band_size = double(n) * (band.upper + band.lower + 1);
  // CVODE's band matrix stores upper + 2 lower + 1 diagonals (room for the LU's fill).
  const double dense_size = double(n) * n,
               band_storage = double(n) * (band.upper + 2.0 * band.lower + 1);
  const double max_entries = static_cast<double>(kMaxLinearEntries);
  LinearSolver kind = opt_.linear_solver;
  if (kind == LinearSolver::Auto) {
    // Below 64 states dense LU unless the band takes under a quarter of its storage (50
    // decoupled loops factor 7x faster on the band); below 16 always.
    const bool small = n < 16 || (n < 64 && 4 * band_storage >= dense_size);
    if ((small || nnz > 0.25 * dense_size) && (dense_size <= max_entries || !assembled))
      kind = LinearSolver::Dense;
    else if (band_storage <= max_entries &&
             (band_size <= 4 * nnz || (!assembled && 4 * (band.upper + band.lower + 1) <= n)))
      kind = LinearSolver::Band;
    else
      kind = assembled ? LinearSolver::Sparse : LinearSolver::Dense;
  }
  const double size = kind == LinearSolver::Dense  ? dense_size
                      : kind == LinearSolver::Band ? band_storage
                                                   : 0.0;
  if (size > max_entries)
    throw ParamError("linear_solver",
                     std::string("the ") + (kind == LinearSolver::Dense ? "dense" : "band") +
                         " Newton matrix of " + std::to_string(n) + " states would hold " +
                         fmt_count(size) + " entries, more than " + fmt_count(max_entries),
                     assembled
                         ? "set linear_solver to \"sparse\" or \"auto\" (KLU keeps the structural "
                           "entries only)"
                         : "set jacobian to \"assembled\" and linear_solver to \"auto\" or "
                           "\"sparse\"");
  if (kind == LinearSolver::Band) {
    is.matrix = MatrixKind::Band;
    is.band_upper = std::min(band.upper, n - 1);
    is.band_lower = std::min(band.lower, n - 1);
    result_.linear_solver = "band (upper " + std::to_string(is.band_upper) + ", lower " +
                            std::to_string(is.band_lower) + ")";
  } else if (kind == LinearSolver::Sparse) {
    is.matrix = MatrixKind::Sparse;
    result_.linear_solver = "sparse (KLU, " + std::to_string(p.nnz()) + " entries)";
  }
  if (!assembled) {
    jac_.reset();
    return;
  }
  is.jacobian = &p;
  const int numeric = jac_->numeric_blocks();
  result_.jacobian = "assembled (" + std::to_string(jac_->colours()) + " colours, " +
                     std::to_string(p.nnz()) + " entries" +
                     (numeric ? ", " + std::to_string(numeric) + " blocks by difference quotients"
                              : std::string()) +
                     ")";
}

void Run::start_integrator(double t0) {
  const Model& m = ev_.model();
  IntegratorSettings is;
  is.bdf = opt_.method == Method::Bdf;
  is.rtol = opt_.rtol;
  // atol = 0 is a pure relative tolerance; the dummy state of a model without states is 0.
  is.atol = m.num_states() == 0 && opt_.atol == 0 ? 1.0 : opt_.atol;
  const double limit = max_step_limit(opt_);
  double hmax = limit > 0 ? limit : kInfinity;
  int limiter = -1;  // the block that limits the step most, or -1 (the max_step setting)
  for (std::size_t b = 0; b < m.blocks().size(); ++b) {
    const double h = m.blocks()[b].block->max_step();
    if (h < hmax) {
      hmax = h;
      limiter = static_cast<int>(b);
    }
  }
  check_step_budget(m, opt_, hmax, limiter);
  is.max_step = std::isfinite(hmax) ? hmax : 0.0;
  is.initial_step = opt_.initial_step;
  choose_linear_solver(m, is);
  for (const auto& fb : m.blocks())
    for (const auto& z : fb.block->zero_crossings())
      is.root_directions.push_back(static_cast<int>(z.direction));
  integ_ = std::make_unique<CvodeIntegrator>(*this, static_cast<int>(ev_.x.size()), t0,
                                             ev_.x.data(), is);
}

void Run::loop() {
  const double t0 = opt_.t_start;
  begin(t0);
  log_.log_now(t0);
  start_integrator(t0);

  double t = t0;
  const double t_end = opt_.t_end;
  // One internal step per call when blocks need every accepted step (or the user logs them);
  // otherwise CVODE's normal mode, which interpolates to each output time itself.
  const bool one_step = log_.every_step() || !ev_.model().hook_blocks().empty();
  // The next time event, asked once per step where everything is consistent (after the step
  // hooks, which may move it) and again after an instant.
  double next = instant_.next_event_time();
  while (t < t_end) {
    stop_.check(t);
    if (instant_.due(next, t)) {  // scheduled "now" by a handler of another event
      ev_.changed = false;
      ev_.restart = false;
      instant_.handle(t, nullptr);
      guards_.chattering(t, result_.events);
      zeno_.check(t, instant_.crossings_fired());
      run_step_hooks();
      if (ev_.restart) integ_->reinit(t, ev_.x.data());
      next = instant_.next_event_time();
    }
    const double t_stop = std::min(t_end, next);
    if (!(t_stop > t))
      throw SolverError("internal: an event at t = " + fmt_time(t_stop) + " was not handled", "",
                        t);
    const double tout = one_step ? t_stop : std::min(t_stop, log_.next_grid_time());
    CvodeIntegrator::Outcome outcome;
    try {
      outcome = integ_->advance(tout, t_stop, one_step);
    } catch (...) {
      log_.salvage(*integ_, t);
      // Tripped in the right-hand side: stop where the solution is.
      if (stop_.tripped()) stop_.raise_if_tripped(std::max(t, integ_->internal_time()));
      if (!ev_.nonfinite.empty()) ev_.nonfinite.raise();  // the cause CVODE could not step past
      if (opt_.atol == 0) explain_zero_atol();
      throw;
    }
    ev_.nonfinite.accept();
    const long steps = integ_->steps();
    check_max_steps(opt_, steps, integ_->time());
    const double t_new = integ_->time();
    if (one_step) log_.log_inside_step(*integ_, t_new);
    std::copy(integ_->state(), integ_->state() + ev_.x.size(), ev_.x.begin());
    ev_.set_frame(t_new, ev_.x.data());
    const bool root = outcome == CvodeIntegrator::Outcome::Root;
    const bool stop = outcome == CvodeIntegrator::Outcome::StopTime;  // also at t_end
    // Between events only what the log, the next event time and the step hooks read; at events
    // everything. Hooks may move the next event: it is asked after them.
    bool due = root || stop;
    if (due)
      ev_.eval_outputs(true);
    else
      ev_.eval_accepted_outputs();
    run_step_hooks();
    if (!due) {
      next = instant_.next_event_time();
      due = instant_.due(next, t_new);
      if (due) ev_.eval_outputs(true);
    }

    // An event instant: see the order of operations in blocksim/simulator.hpp.
    ev_.changed = false;
    ev_.restart = false;
    bool event = false;
    if (due) {
      if (opt_.log_events) log_.record(t_new);  // the left limit
      event = instant_.handle(t_new, root ? integ_.get() : nullptr);
    }
    if (event) {
      guards_.reset_stall();
      guards_.chattering(t_new, result_.events);
      zeno_.check(t_new, instant_.crossings_fired());
      if (opt_.log_events) log_.record(t_new);  // the right limit
      run_step_hooks();  // hooks see the post-event values too: a jump is two points at t_new
      // Only observers' events (quiet_events): the solution is smooth there, go on.
      if (t_new < t_end && ev_.restart) integ_->reinit(t_new, ev_.x.data());
    }
    if (due) next = instant_.next_event_time();
    if (!event) {
      guards_.stall(t_new, integ_->last_step(), steps - steps_, result_.events,
                    ev_.nonfinite.last());
    }
    steps_ = steps;
    log_.log_now(t_new);
    t = t_ = t_new;
    if (opt_.progress) opt_.progress(t);
  }
}

Result Run::run() {
  auto fail = [this](SolverError& e) {
    try {
      ev_.finish_works();              // what the blocks wrote up to the failure (a ToFile's rows)
    } catch (const std::exception&) {  // the run's own error comes first
    }
    result_.ok = false;
    result_.error = e.what();
    if (integ_) result_.stats += integ_->stats();
    e.set_partial_result(std::make_shared<Result>(std::move(result_)));
  };
  load_initial_state();  // bad snapshots and x0 are input errors, not failed runs
  try {
    loop();
    record_final();
    ev_.finish_works();
  } catch (Interrupted& e) {  // stopped between steps: a consistent state to continue from
    try {
      record_final();
    } catch (const Error&) {  // not finite there: the interruption is the run's message
      result_.final_values.clear();
    }
    result_.final_state = std::make_shared<Snapshot>(capture());
    fail(e);
    throw;
  } catch (SolverError& e) {
    fail(e);
    throw;
  } catch (Error& e) {
    // A setting found unusable as the run starts (the Newton matrix's size), with at most the
    // initial row logged: bad input (exit 2), not a failed run.
    if (dynamic_cast<ParamError*>(&e) && result_.t.size() <= 1) throw;
    SolverError wrapped(e.what(), "", ev_.frame.t);
    fail(wrapped);
    throw wrapped;
  } catch (const std::bad_alloc&) {
    SolverError wrapped("out of memory at t = " + fmt_time(ev_.frame.t) + " after logging " +
                            std::to_string(result_.t.size()) + " rows of " +
                            std::to_string(result_.series.size()) + " signals",
                        "log fewer signals (\"log\") or fewer rows (output_step, max_samples)",
                        ev_.frame.t);
    fail(wrapped);
    throw wrapped;
  } catch (const std::exception& e) {
    SolverError wrapped(
        std::string("unexpected error at t = ") + fmt_time(ev_.frame.t) + ": " + e.what(), "",
        ev_.frame.t);
    fail(wrapped);
    throw wrapped;
  }
  result_.stats += integ_->stats();  // the solver's counters next to the engine's event counters
  result_.final_state = std::make_shared<Snapshot>(capture());
  return std::move(result_);
}

}  // namespace sim

Result simulate(const Model& model, const SimOptions& options) {
  sim::check_request(model, options);
  std::unique_ptr<sim::Run> run;
  try {
    run = std::make_unique<sim::Run>(model, options);
  } catch (const Error&) {
    throw;                             // e.g. a signal to log that does not exist
  } catch (const std::exception& e) {  // std::bad_alloc, std::length_error: buffers too large
    const bool memory =
        dynamic_cast<const std::bad_alloc*>(&e) || dynamic_cast<const std::length_error*>(&e);
    SolverError wrapped(
        std::string(memory ? "out of memory" : "unexpected error") +
            " while preparing the run's buffers (" + std::to_string(model.num_states()) +
            " states, " + std::to_string(model.signals().size()) + " signals): " + e.what(),
        memory ? "log fewer signals (\"log\"), or lower max_samples or the output grid's size" : "",
        options.t_start);
    auto partial = std::make_shared<Result>();
    partial->ok = false;
    partial->error = wrapped.what();
    wrapped.set_partial_result(std::move(partial));
    throw wrapped;
  }
  return run->run();
}

Result simulate(const Diagram& diagram, const SimOptions& options) {
  const Model model(diagram, model_options(options));
  return simulate(model, options);
}

}  // namespace blocksim

#include "blocksim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/jacobian.hpp"
#include "blocksim/linearize.hpp"
#include "cvode_integrator.hpp"
#include "event_instant.hpp"
#include "jacobian.hpp"
#include "model_eval.hpp"
#include "output_log.hpp"
#include "run_guards.hpp"
#include "suggest.hpp"

namespace blocksim {
namespace {

using namespace sim;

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
        log_(ev_, opt_, result_),
        instant_(ev_, opt_, result_) {}

  Result run();
  // After run(): df/dx where the run ended, assembled and by central differences.
  JacobianAt jacobian_here();
  // The blocks initialised at t_start, as a run starts, without integrating.
  void start_only() {
    instant_.start(opt_.t_start);
    run_step_hooks();
  }
  // After run() or start_only(): the linear model there (blocksim/linearize.hpp).
  LinearModel linear_model_here(const std::vector<std::string>& inputs,
                                const std::vector<std::string>& outputs);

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
  void run_step_hooks() {
    const Model& m = ev_.model();
    for (int b : m.hook_blocks())
      ev_.guarded(b, [&] { m.blocks()[b].block->on_step_accepted(ev_.context(b), ev_.work(b)); });
  }
  void start_integrator(double t0);
  void choose_linear_solver(const Model& m, IntegratorSettings& is);
  void loop();

  SimOptions opt_;
  Result result_;
  ModelEval ev_;
  StopPoll stop_;
  EventGuards guards_;
  OutputLog log_;
  EventInstant instant_;
  std::unique_ptr<JacobianAssembler> jac_;  // before integ_, which points at its pattern
  std::unique_ptr<CvodeIntegrator> integ_;
  long steps_ = 0;  // internal steps at the previous return
};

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
  LinearSolver kind = opt_.linear_solver;
  if (kind == LinearSolver::Auto) {
    if (n < 64 || nnz > 0.25 * double(n) * n)
      kind = LinearSolver::Dense;
    else if (band_size <= 4 * nnz || (!assembled && 4 * (band.upper + band.lower + 1) <= n))
      kind = LinearSolver::Band;
    else
      kind = assembled ? LinearSolver::Sparse : LinearSolver::Dense;
  }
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
  double hmax = opt_.max_step > 0 ? opt_.max_step : kInfinity;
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
  instant_.start(t0);
  run_step_hooks();
  log_.log_now(t0);
  start_integrator(t0);

  double t = t0;
  const double t_end = opt_.t_end;
  // One internal step per call when blocks need every accepted step (or the user logs them);
  // otherwise CVODE's normal mode, which interpolates to each output time itself.
  const bool one_step = log_.every_step() || !ev_.model().hook_blocks().empty();
  while (t < t_end) {
    stop_.check(t);
    if (instant_.due_now(t)) {  // scheduled "now" by a handler of another event
      ev_.changed = false;
      ev_.restart = false;
      instant_.handle(t, nullptr);
      guards_.chattering(t, result_.events);
      run_step_hooks();
      if (ev_.restart) integ_->reinit(t, ev_.x.data());
    }
    const double t_stop = std::min(t_end, instant_.next_event_time());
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
    ev_.eval_outputs(true);
    run_step_hooks();

    // An event instant: see the order of operations in blocksim/simulator.hpp.
    ev_.changed = false;
    ev_.restart = false;
    const bool root = outcome == CvodeIntegrator::Outcome::Root;
    const bool stop = outcome == CvodeIntegrator::Outcome::StopTime;  // also at t_end
    bool event = false;
    if (root || stop || instant_.due_now(t_new)) {
      if (opt_.log_events) log_.record(t_new);  // the left limit
      event = instant_.handle(t_new, root ? integ_.get() : nullptr);
    }
    if (event) {
      guards_.reset_stall();
      guards_.chattering(t_new, result_.events);
      if (opt_.log_events) log_.record(t_new);  // the right limit
      run_step_hooks();  // hooks see the post-event values too: a jump is two points at t_new
      // Only observers' events (quiet_events): the solution is smooth there, go on.
      if (t_new < t_end && ev_.restart) integ_->reinit(t_new, ev_.x.data());
    } else {
      guards_.stall(t_new, integ_->last_step(), steps - steps_, result_.events,
                    ev_.nonfinite.last());
    }
    steps_ = steps;
    log_.log_now(t_new);
    t = t_new;
    if (opt_.progress) opt_.progress(t);
  }
}

Result Run::run() {
  auto fail = [this](SolverError& e) {
    result_.ok = false;
    result_.error = e.what();
    if (integ_) result_.stats += integ_->stats();
    e.set_partial_result(std::make_shared<Result>(std::move(result_)));
  };
  try {
    loop();
  } catch (SolverError& e) {  // Interrupted too: rethrown as itself
    fail(e);
    throw;
  } catch (Error& e) {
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
  return std::move(result_);
}

JacobianAt Run::jacobian_here() {
  const Model& m = ev_.model();
  JacobianAt out;
  out.n = m.num_states();
  out.t = ev_.frame.t;
  out.x.assign(ev_.x.begin(), ev_.x.begin() + out.n);
  if (out.n == 0) return out;
  if (!jac_) jac_ = std::make_unique<JacobianAssembler>(ev_, opt_.rtol, opt_.atol);
  const auto n = static_cast<std::size_t>(out.n);
  const CscPattern& p = jac_->pattern();
  std::vector<double> values(p.row.size());
  std::vector<double> xs(out.x), f0(n), fp(n), fm(n);
  ev_.set_frame(out.t, xs.data());
  ev_.eval_rhs_outputs();
  ev_.eval_derivatives(f0.data());
  jac_->evaluate(out.t, xs.data(), f0.data(), values.data());
  out.assembled.assign(n * n, 0.0);
  out.structural.assign(n * n, 0);
  for (std::size_t j = 0; j < n; ++j)
    for (int k = p.col_start[j]; k < p.col_start[j + 1]; ++k) {
      out.assembled[p.row[k] * n + j] = values[k];
      out.structural[p.row[k] * n + j] = 1;
    }
  out.central.assign(n * n, 0.0);
  const double typical = opt_.atol > 0 ? opt_.atol / opt_.rtol : 1.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double h = std::cbrt(2.2e-16) * std::max({std::fabs(out.x[j]), typical, 1e-300});
    auto rhs_at = [&](double xj, std::vector<double>& f) {
      xs[j] = xj;
      ev_.set_frame(out.t, xs.data());
      ev_.eval_rhs_outputs();
      ev_.eval_derivatives(f.data());
    };
    rhs_at(out.x[j] + h, fp);
    rhs_at(out.x[j] - h, fm);
    xs[j] = out.x[j];
    for (std::size_t i = 0; i < n; ++i) out.central[i * n + j] = (fp[i] - fm[i]) / (2 * h);
  }
  out.colours = jac_->colours();
  out.numeric_blocks = jac_->numeric_blocks();
  return out;
}

const SignalInfo& analysis_signal(const Model& m, const std::string& name, const char* role) {
  if (const SignalInfo* s = m.find_signal(name)) return *s;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < m.signals().size() && i < 5000; ++i)
    names.push_back(m.signals()[i].name);
  const std::string shown = name.size() <= 200 ? name : name.substr(0, 197) + "...";
  throw DiagramError(std::string("linearize: ") + role + " \"" + shown + "\" is no signal",
                     suggestion_hint(name, names));
}

LinearModel Run::linear_model_here(const std::vector<std::string>& inputs,
                                   const std::vector<std::string>& outputs) {
  const Model& m = ev_.model();
  for (const auto& fb : m.blocks())
    if (fb.type == "TransportDelay" && fb.block->num_states() == 0 &&
        fb.block->jacobian_pattern().empty())
      throw DiagramError("linearize: block \"" + fb.path +
                             "\" (TransportDelay) delays its input, which has no "
                             "finite-dimensional linearisation",
                         "replace the delay by a Pade approximation (a TransferFunction) for the "
                         "analysis, or open the loop before it");
  struct Point {
    int offset;
    std::string name;
  };
  auto expand = [&](const std::vector<std::string>& names, const char* role) {
    std::vector<Point> out;
    for (const auto& n : names) {
      const SignalInfo& s = analysis_signal(m, n, role);
      for (int k = 0; k < s.width; ++k)
        out.push_back({s.offset + k, s.width == 1 ? n : n + "[" + std::to_string(k) + "]"});
    }
    return out;
  };
  const std::vector<Point> in = expand(inputs, "input"), out = expand(outputs, "output");
  const int n = m.num_states();
  const auto nn = static_cast<std::size_t>(n), ni = in.size(), no = out.size();
  LinearModel lm;
  lm.t = ev_.frame.t;
  lm.x.assign(ev_.x.begin(), ev_.x.begin() + n);
  for (int b : m.state_blocks()) {
    const FlatBlock& fb = m.blocks()[b];
    const int nx = fb.block->num_states();
    for (int i = 0; i < nx; ++i)
      lm.states.push_back(nx == 1 ? fb.path : fb.path + "[" + std::to_string(i) + "]");
  }
  for (const Point& p : in) lm.inputs.push_back(p.name);
  for (const Point& p : out) lm.outputs.push_back(p.name);
  lm.A.assign(nn * nn, 0.0);
  lm.B.assign(nn * ni, 0.0);
  lm.C.assign(no * nn, 0.0);
  lm.D.assign(no * ni, 0.0);
  JacobianAssembler jac(ev_, opt_.rtol, opt_.atol, true);
  std::vector<double> xs(lm.x), seed(std::max<std::size_t>(nn, 1), 0.0);
  if (n == 0) xs.assign(1, 0.0);
  auto fail = [&] {
    if (!ev_.nonfinite.empty()) ev_.nonfinite.raise();
    throw SolverError("linearize: a value is not finite at t = " + fmt_time(lm.t), "", lm.t);
  };
  if (!jac.prepare(lm.t, xs.data())) fail();
  // Increments of difference-quotient size (they cancel for blocks with partials).
  const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
  const double typical = opt_.atol > 0 ? opt_.atol / opt_.rtol : 1.0;
  auto column = [&](int inject, double inc, std::vector<double>& top, std::vector<double>& bottom,
                    std::size_t col, std::size_t cols) {
    if (!jac.direction(seed.data(), inject, inject >= 0 ? inc : 0.0)) fail();
    for (std::size_t i = 0; i < nn; ++i) top[i * cols + col] = jac.derivative_tangent()[i] / inc;
    for (std::size_t i = 0; i < no; ++i)
      bottom[i * cols + col] = jac.signal_tangent(out[i].offset) / inc;
  };
  for (std::size_t j = 0; j < nn; ++j) {
    const double inc = srur * std::max({std::fabs(lm.x[j]), typical, 1e-300});
    seed[j] = inc;
    column(-1, inc, lm.A, lm.C, j, nn);
    seed[j] = 0.0;
  }
  for (std::size_t j = 0; j < ni; ++j) {
    const double inc = srur * std::max(1.0, std::fabs(ev_.signals[in[j].offset]));
    column(in[j].offset, inc, lm.B, lm.D, j, ni);
  }
  return lm;
}

// The settings, and that a model compiled to solve algebraic loops is not run with
// algebraic_loops = "error" (which then behaves as if it had been compiled so).
void check_run(const Model& model, const SimOptions& options) {
  check_sim_options(options);
  model.check_loops_allowed(options.algebraic_loops);
}

}  // namespace

LinearModel linearize(const Model& model, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs, const SimOptions& options,
                      bool at_start) {
  check_run(model, options);
  Run run(model, options);
  if (at_start)
    run.start_only();
  else
    run.run();
  return run.linear_model_here(inputs, outputs);
}

JacobianAt jacobian_at(const Model& model, const SimOptions& options) {
  check_run(model, options);
  Run run(model, options);
  run.run();
  return run.jacobian_here();
}

Result simulate(const Model& model, const SimOptions& options) {
  check_run(model, options);
  std::unique_ptr<Run> run;
  try {
    run = std::make_unique<Run>(model, options);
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

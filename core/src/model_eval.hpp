// Evaluating the model at one (t, x) (internal to the simulator): the buffers of one run and the
// loops over the schedule, with every pointer resolved up front so that the right-hand side does
// no look-up, allocation or string work. Errors thrown by a block's methods name the block.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blocksim/model.hpp"
#include "loop_solver.hpp"
#include "run_guards.hpp"

namespace blocksim::sim {

class ModelEval {
 public:
  explicit ModelEval(const Model& m);
  ModelEval(const ModelEval&) = delete;
  ModelEval& operator=(const ModelEval&) = delete;

  const Model& model() const { return model_; }
  const FlatBlock& block(int b) const { return model_.blocks()[b]; }
  // The block of each output in evaluation order (a block with several outputs repeats).
  std::vector<int> evaluation_order() const;
  // The outputs eval_rhs_outputs() evaluates, in its order.
  std::vector<OutputEval> rhs_schedule() const;

  void set_frame(double t, const double* state) {
    frame.t = t;
    frame.x = const_cast<double*>(state);  // Context exposes it read-only
  }

  // Evaluates every output in schedule order. `strict`: a non-finite value is an error now;
  // otherwise it is noted and reported as recoverable (CVODE retries with a smaller step).
  bool eval_outputs(bool strict) {
    run(eval_);
    if (all_finite(signals.data(), model_.signal_size())) return true;
    outputs_not_finite(strict, eval_);
    return false;
  }
  // At accepted points between events and at output times inside a step: only the outputs the
  // logged signals need, those blocks with time events or sample times read (their next event
  // is asked there) and those step hooks read (their block's inputs and outputs), once
  // select_accepted() has chosen them; otherwise every output. Events and every-step logging
  // evaluate every output (eval_outputs).
  void eval_accepted_outputs() {
    if (!accepted_selected_) {
      eval_outputs(true);
      return;
    }
    run(accept_eval_);
    for (const EvalStep& e : accept_eval_)
      if (!all_finite(e.y, e.width)) outputs_not_finite(true, accept_eval_);
  }
  void select_accepted(const std::vector<int>& logged_offsets);
  // Only the outputs the derivatives read (directly or through feedthrough), for the RHS; and
  // only those the zero-crossing functions read, for CVODE's root function. Outputs nothing
  // integrated reads (measurements, displays, logged-only signals) wait for accepted points.
  // With linear blocks folded (fold_linear_rhs), only the outputs non-linear blocks read are
  // computed; the others are substituted into their readers.
  bool eval_rhs_outputs() {
    return folded() ? eval_folded(rhs_fold_, rhs_eval_) : eval_some(rhs_eval_);
  }
  // Step k of the schedule alone (the start initialises blocks between steps); an algebraic
  // loop is solved at its last step, when all its blocks are initialised.
  void eval_output_step(std::size_t k) {
    const EvalStep& e = eval_[k];
    if (e.loop < 0) {
      run_one(e);
      if (!held_.empty()) apply_holds(e);
      return;
    }
    const LoopGroup& g = loops_[e.loop];
    if (k + 1 == g.first + g.steps.size())
      solve_loop(eval_[g.first]);
    else
      run_one(e);
    if (!held_.empty()) apply_holds(e);
  }
  // Signal elements (offsets) held at values whatever their drivers compute, from now on
  // (trim's free inputs): readers see the held value. Not for runs: evaluation then takes a
  // slower path that applies the holds after each step.
  void hold(std::vector<std::pair<int, double>> values) { held_ = std::move(values); }
  bool eval_root_outputs() {
    return roots_folded() ? eval_folded(root_fold_, root_eval_) : eval_some(root_eval_);
  }

  // dx/dt at the frame (outputs evaluated). 0, or 1 for a non-finite derivative (noted). A
  // folded evaluation that is not finite is done again unfolded, which names the block whose
  // output or derivative it is (and is the answer if it is finite).
  int eval_derivatives(double* dx) {
    const bool fold = folded();
    if (fold) {
      eval_rows(dx, dx_terms_.data(), dx_terms_.data() + dx_terms_.size());
      for (int i : dx_zero_rows_) dx[i] = 0.0;
    }
    run_derivatives(fold ? derivs_fold_ : derivs_, dx);
    if (all_finite(dx, model_.num_states())) return 0;
    if (fold) {
      if (!eval_some(rhs_eval_)) return 1;
      run_derivatives(derivs_, dx);
      if (all_finite(dx, model_.num_states())) return 0;
    }
    derivatives_not_finite(dx);
    return 1;
  }

  // Zero-crossing functions at the frame (outputs evaluated), in the model's order.
  void eval_zero_crossings(double* g);

  // For an event handler of block b: may change the states and sets `changed`.
  EventContext event_context(int b) {
    return EventContext(&frame, &model_.blocks()[b].slots, &changed);
  }
  const Context& context(int b) const { return contexts_[b]; }
  // Block b's Work; for a block that keeps none (make_work() gives nullptr) an empty one, so
  // that its step hook still gets a Work to ignore.
  Work& work(int b) const { return work_[b] ? *work_[b] : no_work_; }
  Work* work_or_null(int b) const { return work_[b]; }
  // Work::finish() of every block, in the model's order; the first error names its block (the
  // others still finish).
  void finish_works();

  // Runs f (an event handler of block b), naming the block in any error it throws.
  template <class F>
  void guarded(int b, F&& f) {
    try {
      f();
    } catch (...) {
      rethrow_naming(b);
    }
  }
  // Inside a catch block: rethrows the exception a method of block b threw, naming the block.
  // Exceptions that are not blocksim errors (std::runtime_error, std::bad_alloc, a Python
  // error already converted by the binding) become SolverErrors.
  [[noreturn]] void rethrow_naming(int b) const;

  Frame frame;
  std::vector<double> x, tmp, xd, signals;  // tmp: a state interpolated for logging
  bool changed = false;                     // an event handler changed a state
  bool restart = false;  // a handler ran whose events need a solver restart (not quiet_events)
  void note_handler(int b) { restart = restart || !model_.quiet_events(b); }
  NonFinite nonfinite;

 private:
  // The schedule with every pointer resolved, so the RHS does no look-ups.
  struct EvalStep {
    const Block* block;
    const Context* ctx;
    int port;
    double* y;
    int width;
    int flat;             // index in the model, for messages
    bool linear = false;  // evaluated from its terms lin_[lin_begin, lin_end) (Block::linear())
    bool rows = false;    // folded schedules: linear rows of several steps, dst = signal offsets
    int lin_begin = 0, lin_end = 0;
    int loop = -1;        // the algebraic loop (Model::loops()) it belongs to
    bool solves = false;  // the first step of a loop: the loop is solved here, all its steps
  };
  // An algebraic loop's steps (copies, none `solves`) and its iteration's buffers.
  struct LoopGroup {
    std::size_t first;  // its first step in eval_
    std::vector<EvalStep> steps;
    LoopSolver solver;
  };
  // out[dst] += value * (src >= 0 ? signals[src] : x[-src - 1]): a linear block's output or
  // derivatives from its constant partials.
  struct LinearTerm {
    int dst, src;
    double value;
  };
  // Rows in order, each summed in a register and written once (terms are sorted by row; an
  // accumulation through memory stalled on every store-to-load forward).
  void eval_linear(double* out, int width, int begin, int end) const {
    const double* sig = frame.signals;
    const double* xs = frame.x;
    const LinearTerm* t = lin_.data() + begin;
    const LinearTerm* last = lin_.data() + end;
    for (int k = 0; k < width; ++k) {
      double acc = 0.0;
      for (; t != last && t->dst == k; ++t)
        acc += t->value * (t->src >= 0 ? sig[t->src] : xs[-t->src - 1]);
      out[k] = acc;
    }
  }
  // out[dst] = the sum of a run of terms with that dst, for each run in [t, last). Returns
  // whether every sum is finite (0 * a sum is 0 unless it is infinite or NaN).
  bool eval_rows(double* out, const LinearTerm* t, const LinearTerm* last) const {
    const double* sig = frame.signals;
    const double* xs = frame.x;
    double check = 0.0;
    while (t != last) {
      const int dst = t->dst;
      double acc = 0.0;
      for (; t != last && t->dst == dst; ++t)
        acc += t->value * (t->src >= 0 ? sig[t->src] : xs[-t->src - 1]);
      out[dst] = acc;
      check += acc * 0.0;
    }
    return check == 0.0;
  }
  // A step of linear rows (folded schedules), into the signal buffer; a non-finite sum is
  // noted for eval_folded.
  void run_rows(const EvalStep& e) {
    rows_finite_ = eval_rows(frame.signals, lin_.data() + e.lin_begin, lin_.data() + e.lin_end) &&
                   rows_finite_;
  }
  void run_one(const EvalStep& e) {
    if (e.rows) {
      run_rows(e);
      return;
    }
    if (e.linear) {
      eval_linear(e.y, e.width, e.lin_begin, e.lin_end);
      return;
    }
    try {
      e.block->calc_output(*e.ctx, e.port, e.y);
    } catch (...) {
      rethrow_naming(e.flat);
    }
  }
  void apply_holds(const EvalStep& e) {
    for (const auto& [offset, value] : held_) {
      double* y = frame.signals + offset;
      if (y >= e.y && y < e.y + e.width) *y = value;
    }
  }
  void run(const std::vector<EvalStep>& steps) {
    if (!held_.empty()) {
      run_holding(steps);
      return;
    }
    const EvalStep* e = steps.data();
    const EvalStep* last = e + steps.size();
    while (e != last) {
      e = run_plain(e, last);
      if (e != last) e = solve_loop(*e);
    }
  }
  // run() with holds: each step (or solved loop), then the holds in what it wrote.
  void run_holding(const std::vector<EvalStep>& steps) {
    const EvalStep* e = steps.data();
    const EvalStep* last = e + steps.size();
    while (e != last) {
      const EvalStep* next = e->solves ? solve_loop(*e) : e + 1;
      if (!e->solves) run_one(*e);
      for (; e != next; ++e) apply_holds(*e);
    }
  }
  // Steps from e up to the next that solves a loop (or last); returns where it stopped.
  const EvalStep* run_plain(const EvalStep* e, const EvalStep* last) {
    try {  // free unless something throws: no work per block beyond remembering which one
      for (; e != last && !e->solves; ++e) {
        if (e->rows)
          run_rows(*e);
        else if (e->linear)
          eval_linear(e->y, e->width, e->lin_begin, e->lin_end);
        else
          e->block->calc_output(*e->ctx, e->port, e->y);
      }
    } catch (...) {
      rethrow_naming(e->flat);
    }
    return e;
  }
  // The loop whose first step is e, solved; returns the step after its last. A loop that
  // does not converge is a SolverError; a NaN is left in the buffer for the caller's check.
  const EvalStep* solve_loop(const EvalStep& e) {
    LoopGroup& g = loops_[e.loop];
    const EvalStep* first = g.steps.data();
    const EvalStep* last = first + g.steps.size();
    const auto outcome = g.solver.solve([&] { run_plain(first, last); });
    if (outcome == LoopSolver::Outcome::NotConverged) loop_not_converged(e.loop);
    return &e + g.steps.size();
  }
  [[noreturn]] void loop_not_converged(int loop) const;
  void build_loops();
  bool eval_some(const std::vector<EvalStep>& steps) {
    run(steps);
    for (const EvalStep& e : steps)
      if (!all_finite(e.y, e.width)) {
        outputs_not_finite(false, steps);
        return false;
      }
    return true;
  }
  // A folded schedule; when some value is not finite, the plain one, which names its origin
  // (and is the answer if it is finite).
  bool eval_folded(const std::vector<EvalStep>& folded, const std::vector<EvalStep>& plain) {
    rows_finite_ = true;
    run(folded);
    bool ok = rows_finite_;
    for (const EvalStep& e : folded) ok = ok && all_finite(e.y, e.width);
    return ok || eval_some(plain);
  }
  struct DerivStep {
    const Block* block;
    const Context* ctx;
    int offset;
    int flat;
    int width;  // its states (not read from the block: a cache miss per block in large models)
    bool linear = false;
    int lin_begin = 0, lin_end = 0;
  };
  // The zero-crossing functions' blocks, with what their calls need at hand.
  struct ZcStep {
    const Block* block;
    const Context* ctx;
    int offset;  // its first function in g
    int flat;
  };
  void run_derivatives(const std::vector<DerivStep>& steps, double* dx) {
    const DerivStep* current = nullptr;
    try {
      for (const DerivStep& d : steps) {
        current = &d;
        if (d.linear)
          eval_linear(dx + d.offset, d.width, d.lin_begin, d.lin_end);
        else
          d.block->calc_derivatives(*d.ctx, dx + d.offset);
      }
    } catch (...) {
      rethrow_naming(current->flat);
    }
  }
  bool folded() const { return folded_ && held_.empty(); }
  bool roots_folded() const { return roots_folded_ && held_.empty(); }
  void build_linear_terms();
  // model_fold.cpp: the RHS and the root function with linear blocks folded into their readers.
  struct Folding;
  void fold_linear_rhs();
  void fold_roots();
  bool fold_schedule(Folding& f, const std::vector<EvalStep>& steps, std::vector<EvalStep>& out);
  void coalesce_rows(std::vector<EvalStep>& steps);
  void outputs_not_finite(bool strict, const std::vector<EvalStep>& steps);
  static std::vector<char> needed_outputs(const Model& m,
                                          const std::function<bool(const Block&)>& uses,
                                          const std::vector<int>& outputs = {});
  void derivatives_not_finite(const double* dx);

  const Model& model_;
  std::vector<std::unique_ptr<Work>> owned_work_;
  mutable Work no_work_;  // has no fields: nothing a hook can change
  std::vector<Work*> work_;
  std::vector<Context> contexts_;
  std::vector<EvalStep> eval_, rhs_eval_, root_eval_;  // all, for the RHS, for the roots
  std::vector<EvalStep> accept_eval_;                  // select_accepted()
  bool accepted_selected_ = false;
  // The RHS with linear blocks folded into their readers (fold_linear_rhs), used when folded_:
  // the outputs still computed, the linear blocks' derivatives as one list of rows (dst = the
  // state), those without terms (zero), and the other blocks' derivatives.
  std::vector<EvalStep> rhs_fold_;
  std::vector<LinearTerm> dx_terms_;
  std::vector<int> dx_zero_rows_;
  std::vector<DerivStep> derivs_fold_;
  bool folded_ = false;
  std::vector<EvalStep> root_fold_;  // the root function's outputs, folded the same way
  bool roots_folded_ = false;
  bool rows_finite_ = true;  // run_rows' sums since eval_folded began
  std::vector<LinearTerm> lin_;
  std::vector<DerivStep> derivs_;
  std::vector<ZcStep> zc_steps_;
  std::vector<std::pair<int, double>> held_;
  std::vector<LoopGroup> loops_;
};

}  // namespace blocksim::sim

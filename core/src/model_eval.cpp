#include "model_eval.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <new>

#include "blocksim/errors.hpp"

namespace blocksim::sim {

ModelEval::ModelEval(const Model& m) : model_(m) {
  const int nx = std::max(1, m.num_states());  // CVODE needs N >= 1: a dummy state, dx = 0
  x.assign(nx, 0.0);
  const auto x0 = m.initial_states();
  std::copy(x0.begin(), x0.end(), x.begin());
  tmp.assign(nx, 0.0);
  xd = m.initial_discrete_states();
  if (xd.empty()) xd.push_back(0.0);
  signals.assign(std::max(1, m.signal_size()), 0.0);
  for (const auto& fb : m.blocks()) {
    owned_work_.push_back(fb.block->make_work());
    work_.push_back(owned_work_.back().get());
  }
  frame.xd = xd.data();
  frame.signals = signals.data();
  frame.work = work_.data();
  contexts_.reserve(m.blocks().size());
  for (const auto& fb : m.blocks()) contexts_.emplace_back(&frame, &fb.slots);
  for (const OutputEval& e : m.schedule()) {
    const FlatBlock& fb = m.blocks()[e.block];
    eval_.push_back({fb.block.get(), &contexts_[e.block], e.port,
                     signals.data() + fb.slots.output_offsets[e.port],
                     fb.block->outputs()[e.port].width, e.block});
    eval_.back().loop = e.loop;
  }
  for (int b : m.state_blocks())
    derivs_.push_back({m.blocks()[b].block.get(), &contexts_[b], m.blocks()[b].slots.x_offset, b,
                       m.blocks()[b].block->num_states()});
  build_linear_terms();
  build_loops();
  const auto rhs = needed_outputs(m, [](const Block& b) { return b.num_states() > 0; });
  const auto roots = needed_outputs(m, [](const Block& b) { return !b.zero_crossings().empty(); });
  for (std::size_t k = 0; k < eval_.size(); ++k) {
    if (rhs[k]) rhs_eval_.push_back(eval_[k]);
    if (roots[k]) root_eval_.push_back(eval_[k]);
  }
  for (int b : m.zc_blocks())
    zc_steps_.push_back({m.blocks()[b].block.get(), &contexts_[b], m.blocks()[b].zc_offset, b});
  fold_linear_rhs();
  fold_roots();
}

void ModelEval::select_accepted(const std::vector<int>& logged_offsets) {
  // Step hooks may read their block's own outputs too (context.hpp), unless it says not.
  std::vector<int> outputs = logged_offsets;
  for (int b : model_.hook_blocks())
    if (model_.blocks()[b].block->step_hook_reads_outputs())
      for (int offset : model_.blocks()[b].slots.output_offsets) outputs.push_back(offset);
  const auto need = needed_outputs(
      model_,
      [](const Block& b) {
        return b.has_time_events() || !b.sample_times().empty() || b.wants_step_hook();
      },
      outputs);
  accept_eval_.clear();
  for (std::size_t k = 0; k < eval_.size(); ++k)
    if (need[k]) accept_eval_.push_back(eval_[k]);
  accepted_selected_ = true;
}

// For each step of the schedule: whether the methods of blocks that `uses` selects read it, as
// their input or through the feedthrough of outputs they read (a block's own outputs are valid
// in its event handlers and step hook only: context.hpp), or whether it computes one of
// `outputs` (signal offsets), or feeds one. Drivers come before readers in the schedule, so one
// backward walk finds them all.
std::vector<char> ModelEval::needed_outputs(const Model& m,
                                            const std::function<bool(const Block&)>& uses,
                                            const std::vector<int>& outputs) {
  const auto& sched = m.schedule();
  std::vector<int> step_at(static_cast<std::size_t>(m.signal_size()) + 1, -1);  // offset -> step
  for (std::size_t k = 0; k < sched.size(); ++k) {
    const FlatBlock& fb = m.blocks()[sched[k].block];
    step_at[fb.slots.output_offsets[sched[k].port]] = static_cast<int>(k);
  }
  std::vector<char> need(sched.size(), 0);
  for (int offset : outputs)
    if (step_at[offset] >= 0) need[step_at[offset]] = 1;
  auto mark_input = [&](const FlatBlock& fb, int q) {
    if (!fb.slots.input_connected[q]) return;
    const int k = step_at[fb.slots.input_offsets[q]];
    if (k >= 0) need[k] = 1;
  };
  for (std::size_t b = 0; b < m.blocks().size(); ++b) {
    const FlatBlock& fb = m.blocks()[b];
    if (!uses(*fb.block)) continue;
    for (std::size_t q = 0; q < fb.block->inputs().size(); ++q) mark_input(fb, static_cast<int>(q));
  }
  auto mark_inputs_of = [&](std::size_t k) {
    const FlatBlock& fb = m.blocks()[sched[k].block];
    for (int q : fb.block->outputs()[sched[k].port].feedthrough) mark_input(fb, q);
  };
  for (std::size_t k = sched.size(); k-- > 0;) {
    if (sched[k].loop < 0) {
      if (need[k]) mark_inputs_of(k);
      continue;
    }
    // A loop, met at its last step: needed whole when any step is (its steps read each other).
    const AlgebraicLoop& loop = m.loops()[sched[k].loop];
    const std::size_t first = static_cast<std::size_t>(loop.first);
    const bool any =
        std::any_of(need.begin() + first, need.begin() + k + 1, [](char c) { return c; });
    for (std::size_t j = first; any && j <= k; ++j) need[j] = 1;
    for (std::size_t j = first; any && j <= k; ++j) mark_inputs_of(j);
    k = first;
  }
  return need;
}

// Each loop's steps copied (evaluated by its solver) and its first step marked in eval_; the
// solver writes the torn values into the signal buffer.
void ModelEval::build_loops() {
  for (const AlgebraicLoop& loop : model_.loops()) {
    const std::size_t first = static_cast<std::size_t>(loop.first);
    std::vector<double*> tears;
    for (int t : loop.tears) {
      const SignalInfo& s = model_.signals()[t];
      for (int i = 0; i < s.width; ++i) tears.push_back(signals.data() + s.offset + i);
    }
    std::vector<EvalStep> steps(eval_.begin() + first, eval_.begin() + first + loop.size);
    loops_.push_back({first, std::move(steps), LoopSolver(std::move(tears))});
    eval_[first].solves = true;
  }
}

void ModelEval::loop_not_converged(int loop) const {
  const LoopSolver& s = loops_[loop].solver;
  throw SolverError("algebraic loop through " + model_.loops()[loop].path +
                        " did not converge at t = " + fmt_time(frame.t) + " (residual " +
                        fmt_num(s.residual()) + " after " + std::to_string(s.iterations()) +
                        " Newton iterations)",
                    "the loop may have no solution here: give its signals a better initial "
                    "guess, or break it with a block that does not feed through (UnitDelay, "
                    "Memory, TransportDelay, a TransferFunction with more poles than zeros)",
                    frame.t);
}

std::vector<int> ModelEval::evaluation_order() const {
  std::vector<int> order;
  order.reserve(eval_.size());
  for (const EvalStep& e : eval_) order.push_back(e.flat);
  return order;
}

// Linear blocks' terms, from their partials, evaluated once (they are constants). An entry that
// is a term of an unconnected input (which reads zeros) is left out. Each block's partials are
// computed once and its terms taken port by port from the model's grouping (BlockPattern).
void ModelEval::build_linear_terms() {
  frame.x = x.data();
  const auto nb = model_.blocks().size();
  // Each linear block's partial values, at its offset in one buffer (-1: not yet computed).
  std::vector<int> value_offset(nb, -1);
  std::vector<double> values;
  auto prepare = [&](int b) {
    if (value_offset[b] >= 0) return;
    const FlatBlock& fb = model_.blocks()[b];
    value_offset[b] = static_cast<int>(values.size());
    values.resize(values.size() + fb.pattern->entries.size(), 0.0);
    guarded(b, [&] { fb.block->calc_partials(contexts_[b], values.data() + value_offset[b]); });
  };
  auto add_terms = [&](int b, int port, bool& linear, int& begin, int& end) {
    prepare(b);
    linear = true;
    const FlatBlock& fb = model_.blocks()[b];
    const BlockPattern& pat = *fb.pattern;
    begin = static_cast<int>(lin_.size());
    for (int i = pat.first(port); i < pat.last(port); ++i) {
      const int e = pat.entry(i);
      const Partial& p = pat.entries[e];
      int src;
      if (p.wrt_port < 0) {
        src = -(fb.slots.x_offset + p.wrt_index) - 1;
      } else {
        if (!fb.slots.input_connected[p.wrt_port]) continue;
        src = fb.slots.input_offsets[p.wrt_port] + p.wrt_index;
      }
      lin_.push_back({p.of_index, src, values[value_offset[b] + e]});  // by row: the grouping's
    }
    end = static_cast<int>(lin_.size());
  };
  for (EvalStep& e : eval_)
    if (e.block->linear()) add_terms(e.flat, e.port, e.linear, e.lin_begin, e.lin_end);
  for (DerivStep& d : derivs_)
    if (d.block->linear()) add_terms(d.flat, -1, d.linear, d.lin_begin, d.lin_end);
}

std::vector<OutputEval> ModelEval::rhs_schedule() const {
  std::vector<OutputEval> out;
  for (const EvalStep& e : rhs_eval_) out.push_back({e.flat, e.port, e.loop});
  return out;
}

void ModelEval::outputs_not_finite(bool strict, const std::vector<EvalStep>& steps) {
  for (const EvalStep& e : steps)  // the first in evaluation order is the origin
    if (!all_finite(e.y, e.width)) {
      if (strict) nonfinite.clear();
      nonfinite.note(
          block(e.flat),
          "output \"" + e.block->outputs()[e.port].name + "\"" +
              (e.loop < 0 ? ""
                          : " in the algebraic loop through " + model_.loops()[e.loop].path + ","),
          frame.t);
      break;
    }
  if (strict) nonfinite.raise();
}

void ModelEval::derivatives_not_finite(const double* dx) {
  for (const DerivStep& d : derivs_)
    for (int i = 0, n = d.block->num_states(); i < n; ++i)
      if (!std::isfinite(dx[d.offset + i])) {
        nonfinite.note(block(d.flat), "derivative of state " + std::to_string(i), frame.t);
        return;
      }
}

void ModelEval::eval_zero_crossings(double* g) {
  const ZcStep* z = zc_steps_.data();
  const ZcStep* last = z + zc_steps_.size();
  try {
    for (; z != last; ++z) z->block->calc_zero_crossings(*z->ctx, g + z->offset);
  } catch (...) {
    rethrow_naming(z->flat);
  }
}

void ModelEval::finish_works() {
  std::exception_ptr first;
  for (std::size_t b = 0; b < work_.size(); ++b) {
    if (!work_[b]) continue;
    try {
      guarded(static_cast<int>(b), [&] { work_[b]->finish(); });
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

void ModelEval::rethrow_naming(int b) const {
  const std::string who = describe_block(model_.blocks()[b].path, model_.blocks()[b].type);
  try {
    throw;
  } catch (Error& e) {
    e.add_context(who);
    throw;
  } catch (const std::bad_alloc&) {
    throw SolverError(who + ": out of memory at t = " + fmt_time(frame.t), "", frame.t);
  } catch (const std::exception& e) {
    throw SolverError(who + ": " + e.what() + " (at t = " + fmt_time(frame.t) + ")", "", frame.t);
  } catch (...) {
    throw SolverError(who + ": unknown exception at t = " + fmt_time(frame.t), "", frame.t);
  }
}

}  // namespace blocksim::sim

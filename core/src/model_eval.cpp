#include "model_eval.hpp"

#include <algorithm>
#include <cmath>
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
  for (const auto& fb : m.blocks()) contexts_.emplace_back(&frame, &fb.slots);
  for (const OutputEval& e : m.schedule()) {
    const FlatBlock& fb = m.blocks()[e.block];
    eval_.push_back({fb.block.get(), &contexts_[e.block], e.port,
                     signals.data() + fb.slots.output_offsets[e.port],
                     fb.block->outputs()[e.port].width, e.block});
  }
  for (int b : m.state_blocks())
    derivs_.push_back({m.blocks()[b].block.get(), &contexts_[b], m.blocks()[b].slots.x_offset, b});
}

std::vector<int> ModelEval::evaluation_order() const {
  std::vector<int> order;
  order.reserve(eval_.size());
  for (const EvalStep& e : eval_) order.push_back(e.flat);
  return order;
}

void ModelEval::outputs_not_finite(bool strict) {
  for (const EvalStep& e : eval_)  // the first in evaluation order is the origin
    if (!all_finite(e.y, e.width)) {
      if (strict) nonfinite.clear();
      nonfinite.note(block(e.flat), "output \"" + e.block->outputs()[e.port].name + "\"", frame.t);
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
  int current = -1;
  try {
    for (int b : model_.zc_blocks()) {
      current = b;
      const FlatBlock& fb = model_.blocks()[b];
      fb.block->calc_zero_crossings(contexts_[b], g + fb.zc_offset);
    }
  } catch (...) {
    rethrow_naming(current);
  }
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

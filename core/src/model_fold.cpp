// Folding the linear blocks of the right-hand side and of the root function into their readers,
// once per run.
//
// A linear block's output element is a sum  y_k = sum_j a_kj s_j  over signal elements and
// states (its constant partials, build_linear_terms). Walking a schedule in order, each such
// sum is rewritten over "roots" only (states, outputs of non-linear blocks, and outputs kept in
// the buffer) by substituting the sums of the linear outputs it reads:
//     y_k = sum_j a_kj (sum_i e_ji r_i) = sum_i (sum_j a_kj e_ji) r_i.
// A linear output is still computed (from its folded sum) when a non-linear block of the
// schedule reads it (for the root function: also when a block's zero-crossing functions do), or
// when its folded sum would exceed kMaxFoldedTerms (then its readers see one term instead: the
// fill stays bounded). The linear blocks' derivatives (Integrator, transfer functions, state
// space) are folded the same way, into one list of rows. A chain of gains and sums feeding
// integrators becomes one short sum per derivative, as a hand-written right-hand side computes
// it.
//
// The linear outputs still computed are then grouped by level (coalesce_rows): a step's level is
// one more than the highest of the steps computing what it reads, and each level's linear
// outputs become one list of rows evaluated before the level's other steps. M independent loops
// then cost one pass over M rows and M block calls, not M small steps with a check each.
//
// Accepted points (logging, events, step hooks) evaluate every block as before. Folding is
// skipped for models with algebraic loops, under holds (trim), and when it would not shorten
// the evaluation.
#include <algorithm>
#include <utility>
#include <vector>

#include "model_eval.hpp"

namespace blocksim::sim {
namespace {

constexpr std::size_t kMaxFoldedTerms = 16;

using Term = std::pair<int, double>;  // (src, coefficient): src >= 0 a signal, < 0 a state

// Sorts by source and adds up the coefficients of equal sources.
void merge(std::vector<Term>& row) {
  std::sort(row.begin(), row.end(), [](const Term& a, const Term& b) { return a.first < b.first; });
  std::size_t out = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (out > 0 && row[out - 1].first == row[i].first)
      row[out - 1].second += row[i].second;
    else
      row[out++] = row[i];
  }
  row.resize(out);
}

}  // namespace

// One folding pass: the folded sums found so far and what it may cost.
struct ModelEval::Folding {
  Folding(std::size_t nsig, std::size_t budget_)
      : begin(nsig, -1), end(nsig, -1), kept(nsig, 0), budget(budget_) {}
  // The folded sum of each signal element computed by a linear step and not kept in the
  // buffer: pool[begin[s], end[s]); begin[s] < 0 for roots.
  std::vector<int> begin, end;
  std::vector<Term> pool;
  std::vector<char> kept;  // signal elements that must be in the buffer
  std::size_t budget, used = 0;
  bool over_budget = false;
  std::size_t cost_plain = 0, cost_folded = 0;  // terms, and 2 per step evaluated
  std::vector<Term> row;

  void keep_inputs(const BlockSlots& s) {
    for (std::size_t q = 0; q < s.input_offsets.size(); ++q)
      if (s.input_connected[q])
        std::fill_n(kept.begin() + s.input_offsets[q], s.input_widths[q], 1);
  }
  // The next row (dst == k) of a step's terms, sorted by row, from *t on, over roots.
  void expand(const LinearTerm*& t, const LinearTerm* last, int k) {
    row.clear();
    for (; t != last && t->dst == k; ++t) {
      if (t->src >= 0 && begin[t->src] >= 0) {
        for (int j = begin[t->src]; j < end[t->src]; ++j)
          row.emplace_back(pool[j].first, t->value * pool[j].second);
      } else {
        row.emplace_back(t->src, t->value);
      }
    }
    merge(row);
    used += row.size();
    over_budget = over_budget || used > budget;
  }
};

// Folds `steps` (a subsequence of the schedule) into `out`: non-linear steps as they are,
// linear ones computed from their folded rows or substituted into their readers. False when
// the folded terms went over the budget.
bool ModelEval::fold_schedule(Folding& f, const std::vector<EvalStep>& steps,
                              std::vector<EvalStep>& out) {
  std::vector<Term> rows;  // one step's rows, together
  std::vector<int> row_start;
  for (const EvalStep& e : steps) {
    f.cost_plain += 2 + (e.linear ? static_cast<std::size_t>(e.lin_end - e.lin_begin) : 0);
    if (!e.linear) {
      out.push_back(e);
      f.cost_folded += 2;
      continue;
    }
    const auto offset = static_cast<std::size_t>(e.y - signals.data());
    bool compute = false;
    rows.clear();
    row_start.assign(1, 0);
    const LinearTerm* t = lin_.data() + e.lin_begin;
    const LinearTerm* last = lin_.data() + e.lin_end;
    for (int k = 0; k < e.width && !f.over_budget; ++k) {
      f.expand(t, last, k);
      rows.insert(rows.end(), f.row.begin(), f.row.end());
      row_start.push_back(static_cast<int>(rows.size()));
      compute = compute || f.kept[offset + k] || f.row.size() > kMaxFoldedTerms;
    }
    if (f.over_budget) return false;
    if (!compute) {  // substituted into its readers
      for (int k = 0; k < e.width; ++k) {
        f.begin[offset + k] = static_cast<int>(f.pool.size()) + row_start[k];
        f.end[offset + k] = static_cast<int>(f.pool.size()) + row_start[k + 1];
      }
      f.pool.insert(f.pool.end(), rows.begin(), rows.end());
      continue;
    }
    EvalStep folded = e;
    folded.lin_begin = static_cast<int>(lin_.size());
    for (int k = 0; k < e.width; ++k)
      for (int r = row_start[k]; r < row_start[k + 1]; ++r)
        lin_.push_back({k, rows[r].first, rows[r].second});
    folded.lin_end = static_cast<int>(lin_.size());
    f.cost_folded += 2 + static_cast<std::size_t>(folded.lin_end - folded.lin_begin);
    out.push_back(folded);
  }
  return true;
}

// The folded steps reordered by level, each level's linear steps as one step of rows (dst: the
// signal offset) before its other steps. A non-linear step's level counts the inputs its output
// feeds through (the only ones its output may read), and never falls below that of an earlier
// step of its block (a block's ports keep their order).
void ModelEval::coalesce_rows(std::vector<EvalStep>& steps) {
  std::vector<int> level_of(signals.size(), 0);  // signal element -> the level computing it
  std::vector<int> block_level(model_.blocks().size(), 0);
  std::vector<int> level(steps.size());
  int top = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const EvalStep& e = steps[k];
    int l = block_level[e.flat];
    if (e.linear) {
      for (int i = e.lin_begin; i < e.lin_end; ++i)
        if (lin_[i].src >= 0) l = std::max(l, level_of[lin_[i].src]);
    } else {
      const BlockSlots& s = block(e.flat).slots;
      for (int q : e.block->outputs()[e.port].feedthrough)
        if (s.input_connected[q])
          for (int i = 0; i < s.input_widths[q]; ++i)
            l = std::max(l, level_of[s.input_offsets[q] + i]);
    }
    level[k] = block_level[e.flat] = l + 1;
    const auto offset = e.y - signals.data();
    std::fill_n(level_of.begin() + offset, e.width, l + 1);
    top = std::max(top, l + 1);
  }
  std::vector<std::vector<std::size_t>> at(static_cast<std::size_t>(top) + 1);
  for (std::size_t k = 0; k < steps.size(); ++k) at[level[k]].push_back(k);
  std::vector<EvalStep> out;
  for (const auto& ks : at) {
    EvalStep rows{nullptr, nullptr, 0, signals.data(), 0, -1};
    rows.rows = true;
    rows.lin_begin = static_cast<int>(lin_.size());
    for (std::size_t k : ks) {
      const EvalStep& e = steps[k];
      if (!e.linear) continue;
      const int offset = static_cast<int>(e.y - signals.data());
      for (int i = e.lin_begin; i < e.lin_end; ++i)
        lin_.push_back({offset + lin_[i].dst, lin_[i].src, lin_[i].value});
    }
    rows.lin_end = static_cast<int>(lin_.size());
    if (rows.lin_end > rows.lin_begin) out.push_back(rows);
    for (std::size_t k : ks)
      if (!steps[k].linear) out.push_back(steps[k]);
  }
  steps = std::move(out);
}

void ModelEval::fold_linear_rhs() {
  if (!loops_.empty()) return;
  const std::size_t lin_before = lin_.size();
  // The folded terms may not grow past a few times the plain ones (a wide matrix gain reading
  // folded signals would): past this budget the RHS is left unfolded.
  Folding f(std::max<std::size_t>(1, signals.size()), 4 * lin_before + 4096);
  for (const EvalStep& e : rhs_eval_)
    if (!e.linear) f.keep_inputs(block(e.flat).slots);
  for (const DerivStep& d : derivs_)
    if (!d.linear) f.keep_inputs(block(d.flat).slots);
  bool ok = fold_schedule(f, rhs_eval_, rhs_fold_);
  for (std::size_t i = 0; i < derivs_.size() && ok; ++i) {
    const DerivStep& d = derivs_[i];
    f.cost_plain += 2 + (d.linear ? static_cast<std::size_t>(d.lin_end - d.lin_begin) : 0);
    if (!d.linear) {
      derivs_fold_.push_back(d);
      f.cost_folded += 2;
      continue;
    }
    const LinearTerm* t = lin_.data() + d.lin_begin;
    const LinearTerm* last = lin_.data() + d.lin_end;
    for (int k = 0; k < d.width && !f.over_budget; ++k) {
      f.expand(t, last, k);
      if (f.row.empty()) dx_zero_rows_.push_back(d.offset + k);
      for (const Term& term : f.row) dx_terms_.push_back({d.offset + k, term.first, term.second});
      f.cost_folded += f.row.size();
    }
    ok = !f.over_budget;
  }
  folded_ = ok && f.cost_folded < f.cost_plain;
  if (folded_) {
    coalesce_rows(rhs_fold_);
    return;
  }
  lin_.resize(lin_before);
  rhs_fold_.clear();
  dx_terms_.clear();
  dx_zero_rows_.clear();
  derivs_fold_.clear();
}

void ModelEval::fold_roots() {
  if (!loops_.empty() || zc_steps_.empty()) return;
  const std::size_t lin_before = lin_.size();
  Folding f(std::max<std::size_t>(1, signals.size()), 4 * lin_before + 4096);
  for (const ZcStep& z : zc_steps_) f.keep_inputs(block(z.flat).slots);
  for (const EvalStep& e : root_eval_)
    if (!e.linear) f.keep_inputs(block(e.flat).slots);
  roots_folded_ = fold_schedule(f, root_eval_, root_fold_) && f.cost_folded < f.cost_plain;
  if (roots_folded_) {
    coalesce_rows(root_fold_);
    return;
  }
  lin_.resize(lin_before);
  root_fold_.clear();
}

}  // namespace blocksim::sim

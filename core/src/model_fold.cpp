// Folding the linear blocks of the right-hand side into their readers, once per run.
//
// A linear block's output element is a sum  y_k = sum_j a_kj s_j  over signal elements and
// states (its constant partials, build_linear_terms). Walking the RHS schedule in order, each
// such sum is rewritten over "roots" only (states, outputs of non-linear blocks, and outputs kept
// in the buffer) by substituting the sums of the linear outputs it reads:
//     y_k = sum_j a_kj (sum_i e_ji r_i) = sum_i (sum_j a_kj e_ji) r_i.
// A linear output is still computed (from its folded sum) when a non-linear block on the RHS
// path reads it, or when its folded sum would exceed kMaxFoldedTerms (then its readers see one
// term instead: the fill stays bounded). The linear blocks' derivatives (Integrator, transfer
// functions, state space) are folded the same way, into one list of rows. A chain of gains and sums
// feeding integrators becomes one short sum per derivative, as a hand-written right-hand side
// computes it.
//
// Only the RHS is folded: accepted points (logging, events, step hooks) and the root function
// evaluate every block as before. Folding is skipped for models with algebraic loops, under
// holds (trim), and when it would not shorten the evaluation.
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

void ModelEval::fold_linear_rhs() {
  if (!loops_.empty()) return;
  const auto nsig = static_cast<std::size_t>(std::max(1, model_.signal_size()));
  // The folded sum of each signal element computed by a linear RHS step and not kept in the
  // buffer: pool[begin[s], end[s]); begin[s] < 0 for roots.
  std::vector<int> begin(nsig, -1), end(nsig, -1);
  std::vector<Term> pool;
  // Signal elements a non-linear block on the RHS path reads: they must be in the buffer.
  std::vector<char> kept(nsig, 0);
  auto keep_inputs = [&](int b) {
    const BlockSlots& s = model_.blocks()[b].slots;
    for (std::size_t q = 0; q < s.input_offsets.size(); ++q)
      if (s.input_connected[q])
        std::fill_n(kept.begin() + s.input_offsets[q], s.input_widths[q], 1);
  };
  for (const EvalStep& e : rhs_eval_)
    if (!e.linear) keep_inputs(e.flat);
  for (const DerivStep& d : derivs_)
    if (!d.linear) keep_inputs(d.flat);

  const std::size_t lin_before = lin_.size();
  // The folded terms may not grow past a few times the plain ones (a wide matrix gain reading
  // folded signals would): past this budget the RHS is left unfolded.
  const std::size_t budget = 4 * lin_before + 4096;
  std::size_t used = 0;
  std::vector<Term> row;
  // The next row (dst == k) of a step's terms, sorted by row, from *t on, over roots.
  auto expand = [&](const LinearTerm*& t, const LinearTerm* last, int k) {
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
  };
  std::size_t cost_plain = 0, cost_folded = 0;  // terms, and 2 per step evaluated
  std::vector<Term> rows;                       // one step's rows, together
  std::vector<int> row_start;
  bool over_budget = false;
  for (const EvalStep& e : rhs_eval_) {
    cost_plain += 2 + (e.linear ? static_cast<std::size_t>(e.lin_end - e.lin_begin) : 0);
    if (!e.linear) {
      rhs_fold_.push_back(e);
      cost_folded += 2;
      continue;
    }
    const auto offset = static_cast<std::size_t>(e.y - signals.data());
    bool compute = false;
    rows.clear();
    row_start.assign(1, 0);
    const LinearTerm* t = lin_.data() + e.lin_begin;
    const LinearTerm* last = lin_.data() + e.lin_end;
    for (int k = 0; k < e.width && !over_budget; ++k) {
      expand(t, last, k);
      rows.insert(rows.end(), row.begin(), row.end());
      row_start.push_back(static_cast<int>(rows.size()));
      compute = compute || kept[offset + k] || row.size() > kMaxFoldedTerms;
      over_budget = used > budget;
    }
    if (over_budget) break;
    if (!compute) {  // substituted into its readers
      for (int k = 0; k < e.width; ++k) {
        begin[offset + k] = static_cast<int>(pool.size()) + row_start[k];
        end[offset + k] = static_cast<int>(pool.size()) + row_start[k + 1];
      }
      pool.insert(pool.end(), rows.begin(), rows.end());
      continue;
    }
    EvalStep f = e;
    f.lin_begin = static_cast<int>(lin_.size());
    for (int k = 0; k < e.width; ++k)
      for (int r = row_start[k]; r < row_start[k + 1]; ++r)
        lin_.push_back({k, rows[r].first, rows[r].second});
    f.lin_end = static_cast<int>(lin_.size());
    cost_folded += 2 + static_cast<std::size_t>(f.lin_end - f.lin_begin);
    rhs_fold_.push_back(f);
  }
  for (std::size_t i = 0; i < derivs_.size() && !over_budget; ++i) {
    const DerivStep& d = derivs_[i];
    cost_plain += 2 + (d.linear ? static_cast<std::size_t>(d.lin_end - d.lin_begin) : 0);
    if (!d.linear) {
      derivs_fold_.push_back(d);
      cost_folded += 2;
      continue;
    }
    const LinearTerm* t = lin_.data() + d.lin_begin;
    const LinearTerm* last = lin_.data() + d.lin_end;
    for (int k = 0; k < d.width && !over_budget; ++k) {
      expand(t, last, k);
      if (row.empty()) dx_zero_rows_.push_back(d.offset + k);
      for (const Term& term : row) dx_terms_.push_back({d.offset + k, term.first, term.second});
      cost_folded += row.size();
      over_budget = used > budget;
    }
  }
  folded_ = !over_budget && cost_folded < cost_plain;
  if (!folded_) {
    lin_.resize(lin_before);
    rhs_fold_.clear();
    dx_terms_.clear();
    dx_zero_rows_.clear();
    derivs_fold_.clear();
  }
}

}  // namespace blocksim::sim

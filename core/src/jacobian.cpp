#include "jacobian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace blocksim::sim {

JacobianAssembler::JacobianAssembler(ModelEval& ev, double rtol, double atol, bool all_outputs)
    : ev_(ev), rtol_(rtol), atol_(atol), all_outputs_(all_outputs) {
  const Model& m = ev.model();
  n_ = m.num_states();
  signal_size_ = static_cast<int>(ev.signals.size());
  const auto nb = m.blocks().size();

  // The blocks the derivatives read: those with states and those whose outputs they read.
  std::vector<char> relevant(nb, 0);
  for (int b : m.state_blocks()) relevant[b] = 1;
  for (const OutputEval& e : all_outputs ? m.schedule() : ev.rhs_schedule()) relevant[e.block] = 1;
  partial_offset_.assign(nb, -1);
  partial_count_.assign(nb, 0);
  block_inputs_start_.assign(nb + 1, 0);
  int values = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const FlatBlock& fb = m.blocks()[b];
    const auto& pattern = fb.pattern->entries;
    if (relevant[b]) {
      if (fb.block->provides_partials() && !pattern.empty()) {
        partial_offset_[b] = values;
        partial_count_[b] = static_cast<int>(pattern.size());
        values += partial_count_[b];
        providers_.push_back(static_cast<int>(b));
      } else if (!pattern.empty()) {
        ++numeric_blocks_;
        for (std::size_t q = 0; q < fb.block->inputs().size(); ++q)
          if (fb.slots.input_connected[q])
            for (int k = 0; k < fb.slots.input_widths[q]; ++k)
              block_inputs_.push_back(fb.slots.input_offsets[q] + k);
      }
    }
    block_inputs_start_[b + 1] = static_cast<int>(block_inputs_.size());
  }
  partials_.assign(static_cast<std::size_t>(std::max(values, 1)), 0.0);
  constant_ = numeric_blocks_ == 0 && std::all_of(providers_.begin(), providers_.end(), [&](int b) {
                return m.blocks()[b].block->linear();
              });
  build_segments();
  build_loops();
  build_pattern();

  std::vector<int> colour = colour_columns(pattern_, num_colours_);
  colour_start_.assign(static_cast<std::size_t>(num_colours_) + 1, 0);
  for (int c : colour) ++colour_start_[c + 1];
  for (int c = 0; c < num_colours_; ++c) colour_start_[c + 1] += colour_start_[c];
  colour_columns_.resize(colour.size());
  std::vector<int> next(colour_start_.begin(), colour_start_.end() - 1);
  for (int j = 0; j < n_; ++j) colour_columns_[next[colour[j]]++] = j;

  x_.assign(static_cast<std::size_t>(n_), 0.0);
  fx_.assign(static_cast<std::size_t>(n_), 0.0);
  tangent_.assign(static_cast<std::size_t>(signal_size_ + n_), 0.0);
  dtangent_.assign(static_cast<std::size_t>(n_), 0.0);
  int widest = 1, most_inputs = 1;
  for (const Segment& s : segments_) widest = std::max(widest, s.size);
  for (std::size_t b = 0; b < nb; ++b) {
    const int k = block_inputs_start_[b + 1] - block_inputs_start_[b];
    most_inputs = std::max(most_inputs, k + m.blocks()[b].block->num_states());
  }
  scratch_.assign(static_cast<std::size_t>(widest), 0.0);
  scratch_minus_.assign(static_cast<std::size_t>(widest), 0.0);
  saved_.assign(static_cast<std::size_t>(most_inputs), 0.0);
}

int JacobianAssembler::source_index(const FlatBlock& fb, int wrt_port, int wrt_index) const {
  if (wrt_port < 0) return signal_size_ + fb.slots.x_offset + wrt_index;
  if (!fb.slots.input_connected[wrt_port]) return -1;  // reads zeros
  return fb.slots.input_offsets[wrt_port] + wrt_index;
}

// Segments in evaluation order (the outputs the derivatives read, then every block's
// derivatives), each providing block's entries as terms.
void JacobianAssembler::build_segments() {
  const Model& m = ev_.model();
  auto add = [&](int b, int port, int dst, int size, int loop) {
    const FlatBlock& fb = m.blocks()[b];
    const BlockPattern& pat = *fb.pattern;
    Segment s{b,   port, partial_offset_[b] < 0 && !pat.entries.empty(),
              dst, size, static_cast<int>(terms_.size()),
              0};
    s.loop = loop;
    if (!s.numeric && !pat.entries.empty())
      for (int i = pat.first(port); i < pat.last(port); ++i) {
        const int e = pat.entry(i);
        const Partial& p = pat.entries[e];
        const int src = source_index(fb, p.wrt_port, p.wrt_index);
        if (src >= 0) terms_.push_back({dst + p.of_index, src, partial_offset_[b] + e});
      }
    s.term_end = static_cast<int>(terms_.size());
    segments_.push_back(s);
  };
  for (const OutputEval& e : all_outputs_ ? m.schedule() : ev_.rhs_schedule()) {
    const FlatBlock& fb = m.blocks()[e.block];
    add(e.block, e.port, fb.slots.output_offsets[e.port], fb.block->outputs()[e.port].width,
        e.loop);
  }
  for (int b : m.state_blocks())
    add(b, -1, m.blocks()[b].slots.x_offset, m.blocks()[b].block->num_states(), -1);
}

// Each loop's run of segments (consecutive, as in the schedule) and its torn elements.
void JacobianAssembler::build_loops() {
  const Model& m = ev_.model();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const int loop = segments_[i].loop;
    if (loop < 0 || (i > 0 && segments_[i - 1].loop == loop)) continue;
    LoopTangents g;
    g.begin = static_cast<int>(i);
    g.end = g.begin;
    while (g.end < static_cast<int>(segments_.size()) && segments_[g.end].loop == loop) ++g.end;
    for (int t : m.loops()[loop].tears)
      for (int k = 0; k < m.signals()[t].width; ++k) g.tears.push_back(m.signals()[t].offset + k);
    const auto n = static_cast<Eigen::Index>(g.tears.size());
    g.a.resize(n, n);
    g.b.resize(n);
    g.dv.resize(n);
    g.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
    segments_[i].group = static_cast<int>(groups_.size());
    groups_.push_back(std::move(g));
  }
}

// The states each output element depends on, along the evaluation order (a stamp per row
// removes duplicates), then the same for each derivative: the rows of df/dx.
void JacobianAssembler::build_pattern() {
  const Model& m = ev_.model();
  std::vector<int> dep_begin(static_cast<std::size_t>(signal_size_), 0), dep_end(dep_begin);
  std::vector<int> deps;  // the sets of every output element, back to back
  std::vector<int> stamp(static_cast<std::size_t>(n_), -1);
  std::vector<int> row_begin(static_cast<std::size_t>(n_), 0), row_end(row_begin);
  int row_id = 0;
  std::vector<int> order;
  // A loop's outputs each depend on everything the loop reads: the union of its rows (whose
  // sources inside the loop were not all known when they were formed) replaces each of them.
  auto merge_loop = [&](const LoopTangents& g, int first_dep) {
    const int begin = static_cast<int>(deps.size());
    for (int c = first_dep; c < begin; ++c)
      if (stamp[deps[c]] != row_id) {
        stamp[deps[c]] = row_id;
        deps.push_back(deps[c]);
      }
    ++row_id;
    const int end = static_cast<int>(deps.size());
    for (int k = g.begin; k < g.end; ++k)
      for (int i = 0; i < segments_[k].size; ++i) {
        dep_begin[segments_[k].dst + i] = begin;
        dep_end[segments_[k].dst + i] = end;
      }
  };
  int loop_first_dep = 0, open_loop = -1;  // the loop being walked: its first dependency
  for (std::size_t si = 0; si < segments_.size(); ++si) {
    const Segment& s = segments_[si];
    if (s.group >= 0) {
      loop_first_dep = static_cast<int>(deps.size());
      open_loop = s.group;
    }
    const FlatBlock& fb = m.blocks()[s.block];
    const BlockPattern& grouped = *fb.pattern;
    const auto& pat = grouped.entries;
    order.clear();  // this segment's entries by row
    if (!pat.empty())
      for (int i = grouped.first(s.port); i < grouped.last(s.port); ++i)
        order.push_back(grouped.entry(i));
    std::size_t e = 0;
    for (int k = 0; k < s.size; ++k, ++row_id) {
      const int begin = static_cast<int>(deps.size());
      auto add = [&](int col) {
        if (stamp[col] != row_id) {
          stamp[col] = row_id;
          deps.push_back(col);
        }
      };
      for (; e < order.size() && pat[order[e]].of_index == k; ++e) {
        const Partial& p = pat[order[e]];
        const int src = source_index(fb, p.wrt_port, p.wrt_index);
        if (src < 0) continue;
        if (src >= signal_size_) {
          add(src - signal_size_);
        } else {
          for (int c = dep_begin[src]; c < dep_end[src]; ++c) add(deps[c]);
        }
      }
      const int end = static_cast<int>(deps.size());
      if (s.port >= 0) {
        dep_begin[s.dst + k] = begin;
        dep_end[s.dst + k] = end;
      } else {
        row_begin[s.dst + k] = begin;
        row_end[s.dst + k] = end;
      }
    }
    const bool loop_ends =
        s.loop >= 0 && (si + 1 == segments_.size() || segments_[si + 1].loop != s.loop);
    if (loop_ends) merge_loop(groups_[open_loop], loop_first_dep);
  }
  std::vector<int> row_start(static_cast<std::size_t>(n_) + 1, 0), cols;
  for (int i = 0; i < n_; ++i) {
    cols.insert(cols.end(), deps.begin() + row_begin[i], deps.begin() + row_end[i]);
    row_start[i + 1] = static_cast<int>(cols.size());
  }
  pattern_ = pattern_from_rows(n_, row_start, cols);
}

bool JacobianAssembler::prepare_values(double t, const double* fx) {
  if (!fx && numeric_blocks_ > 0) {
    if (ev_.eval_derivatives(fx_.data()) != 0) return false;
    fx = fx_.data();
  }
  base_f_ = fx;
  const Model& m = ev_.model();
  for (int b : providers_) {
    double* v = partials_.data() + partial_offset_[b];
    ev_.guarded(b, [&] { m.blocks()[b].block->calc_partials(ev_.context(b), v); });
    if (!all_finite(v, partial_count_[b])) {
      ev_.nonfinite.note(m.blocks()[b], "a partial derivative", t);
      return false;
    }
  }
  return true;
}

bool JacobianAssembler::prepare(double t, const double* x) {
  std::copy(x, x + n_, x_.begin());
  ev_.set_frame(t, x_.data());
  if (!(all_outputs_ ? ev_.eval_outputs(false) : ev_.eval_rhs_outputs())) return false;
  return prepare_values(t, nullptr);
}

bool JacobianAssembler::direction(const double* state_seed, int inject, double amount) {
  std::copy(state_seed, state_seed + n_, tangent_.begin() + signal_size_);
  inject_ = inject;
  inject_amount_ = amount;
  const bool ok = run_segments();
  inject_ = -1;
  std::fill(tangent_.begin() + signal_size_, tangent_.end(), 0.0);
  return ok;
}

int JacobianAssembler::evaluate(double t, const double* x, const double* fx, double* values) {
  const bool cache = constant_ && opened_.empty();
  if (cache && !constant_values_.empty()) {
    std::copy(x, x + n_, x_.begin());
    ev_.set_frame(t, x_.data());
    std::copy(constant_values_.begin(), constant_values_.end(), values);
    return 0;
  }
  const int flag = evaluate_now(t, x, fx, values);
  if (cache && flag == 0) constant_values_.assign(values, values + pattern_.nnz());
  return flag;
}

int JacobianAssembler::evaluate_now(double t, const double* x, const double* fx, double* values) {
  std::copy(x, x + n_, x_.begin());
  ev_.set_frame(t, x_.data());
  if (!ev_.eval_rhs_outputs()) return 1;
  if (!prepare_values(t, fx)) return 1;
  // Each seed column is scaled to the increment CVODE's own difference quotient would use for
  // that state, sqrt(eps) times its size (|x|, or atol/rtol, where the tolerances balance): then
  // a block differentiated numerically sees the perturbation CVODE's would, and for the others
  // the scale cancels.
  const double srur = std::sqrt(std::numeric_limits<double>::epsilon());
  const double typical = atol_ > 0 ? atol_ / rtol_ : 0.0;
  for (int c = 0; c < num_colours_; ++c) {
    const int* first = colour_columns_.data() + colour_start_[c];
    const int* last = colour_columns_.data() + colour_start_[c + 1];
    for (const int* j = first; j != last; ++j) {
      const double size = std::max(std::fabs(x_[*j]), typical);
      tangent_[signal_size_ + *j] = srur * (size > 0 ? size : 1.0);
    }
    if (!run_segments()) return 1;
    for (const int* j = first; j != last; ++j) {
      const double inc = tangent_[signal_size_ + *j];
      tangent_[signal_size_ + *j] = 0.0;
      for (int k = pattern_.col_start[*j]; k < pattern_.col_start[*j + 1]; ++k)
        values[k] = dtangent_[pattern_.row[k]] / inc;
    }
  }
  return 0;
}

bool JacobianAssembler::run_segments() {
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    if (s.group < 0) {
      if (!run_segment(s)) return false;
      continue;
    }
    LoopTangents& g = groups_[s.group];
    if (!loop_tangents(g)) return false;
    i = static_cast<std::size_t>(g.end) - 1;
  }
  return true;
}

bool JacobianAssembler::run_segment(const Segment& s) {
  double* out = s.port < 0 ? dtangent_.data() : tangent_.data();
  if (s.numeric) {
    if (!numeric_segment(s, out)) return false;
  } else {
    std::fill(out + s.dst, out + s.dst + s.size, 0.0);
    for (int k = s.term_begin; k < s.term_end; ++k) {
      const Term& term = terms_[k];
      out[term.dst] += partials_[term.value] * tangent_[term.src];
    }
  }
  if (s.port < 0) return true;
  for (std::size_t i = 0; i < opened_.size(); ++i)  // loop openings: keep the driver's, cut
    if (opened_[i] >= s.dst && opened_[i] < s.dst + s.size) {
      driver_[i] = out[opened_[i]];
      out[opened_[i]] = 0.0;
    }
  if (inject_ >= s.dst && inject_ < s.dst + s.size)
    out[inject_] += inject_amount_;  // an analysis point: readers see the signal perturbed
  return true;
}

// The loop's segments once, from the torn elements' tangents as they are.
bool JacobianAssembler::loop_pass(const LoopTangents& g) {
  for (int k = g.begin; k < g.end; ++k)
    if (!run_segment(segments_[k])) return false;
  return true;
}

// The loop's tangents: b from a pass with the torn tangents 0, I - G_v column by column from
// passes with one torn tangent set (to the size of b, which a numerically differentiated block
// needs), then dv and a last pass. A seed the loop does not see (b = 0) costs one pass.
bool JacobianAssembler::loop_tangents(LoopTangents& g) {
  const auto n = static_cast<Eigen::Index>(g.tears.size());
  for (int t : g.tears) tangent_[t] = 0.0;
  if (!loop_pass(g)) return false;
  for (Eigen::Index i = 0; i < n; ++i) g.b[i] = tangent_[g.tears[i]];
  const double h = g.b.cwiseAbs().maxCoeff();
  if (h == 0.0) return true;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) tangent_[g.tears[i]] = i == j ? h : 0.0;
    if (!loop_pass(g)) return false;
    for (Eigen::Index i = 0; i < n; ++i)
      g.a(i, j) = (i == j ? 1.0 : 0.0) - (tangent_[g.tears[i]] - g.b[i]) / h;
  }
  g.lu.compute(g.a);
  g.dv = g.lu.solve(g.b);
  for (Eigen::Index i = 0; i < n; ++i) tangent_[g.tears[i]] = g.dv[i];
  return loop_pass(g);
}

// The block's change along its inputs' and states' tangents (already of difference-quotient
// size, see evaluate()), by one evaluation of its own method at the perturbed values, written
// in place and restored.
bool JacobianAssembler::numeric_segment(const Segment& s, double* out) {
  const FlatBlock& fb = ev_.model().blocks()[s.block];
  const int* in_first = block_inputs_.data() + block_inputs_start_[s.block];
  const int n_in = block_inputs_start_[s.block + 1] - block_inputs_start_[s.block];
  const int x0 = fb.slots.x_offset, nx = fb.block->num_states();
  double* sig = ev_.signals.data();
  const double* dx = tangent_.data() + signal_size_;
  bool moves = false;
  for (int i = 0; i < n_in && !moves; ++i) moves = tangent_[in_first[i]] != 0.0;
  for (int j = x0; j < x0 + nx && !moves; ++j) moves = dx[j] != 0.0;
  if (!moves) {
    std::fill(out + s.dst, out + s.dst + s.size, 0.0);
    return true;
  }
  for (int i = 0; i < n_in; ++i) saved_[i] = sig[in_first[i]];  // all first: inputs may alias
  for (int j = 0; j < nx; ++j) saved_[n_in + j] = x_[x0 + j];
  // The block's method at the values moved by `sign` times the tangents, into `y`.
  auto evaluate_moved = [&](double sign, double* y) {
    for (int i = 0; i < n_in; ++i) sig[in_first[i]] = saved_[i] + sign * tangent_[in_first[i]];
    for (int j = 0; j < nx; ++j) x_[x0 + j] = saved_[n_in + j] + sign * dx[x0 + j];
    try {
      if (s.port < 0)
        fb.block->calc_derivatives(ev_.context(s.block), y);
      else
        fb.block->calc_output(ev_.context(s.block), s.port, y);
    } catch (...) {
      for (int i = 0; i < n_in; ++i) sig[in_first[i]] = saved_[i];
      for (int j = 0; j < nx; ++j) x_[x0 + j] = saved_[n_in + j];
      ev_.rethrow_naming(s.block);
    }
    for (int i = 0; i < n_in; ++i) sig[in_first[i]] = saved_[i];
    for (int j = 0; j < nx; ++j) x_[x0 + j] = saved_[n_in + j];
  };
  evaluate_moved(1.0, scratch_.data());
  if (central_) {  // (f(v + d) - f(v - d)) / 2: second-order accurate, for linearisation
    evaluate_moved(-1.0, scratch_minus_.data());
    for (int k = 0; k < s.size; ++k) out[s.dst + k] = 0.5 * (scratch_[k] - scratch_minus_[k]);
  } else {
    const double* base = s.port < 0 ? base_f_ + s.dst : sig + s.dst;
    for (int k = 0; k < s.size; ++k) out[s.dst + k] = scratch_[k] - base[k];
  }
  if (!all_finite(out + s.dst, s.size)) {
    ev_.nonfinite.note(
        fb, "a difference quotient of its " + std::string(s.port < 0 ? "derivatives" : "outputs"),
        ev_.frame.t);
    return false;
  }
  return true;
}

}  // namespace blocksim::sim

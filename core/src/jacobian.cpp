#include "jacobian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>

#include "run_cache.hpp"

namespace blocksim::sim {

namespace {

int source_index(const FlatBlock& fb, int wrt_port, int wrt_index, int signal_size) {  // -1: none
  if (wrt_port < 0) return signal_size + fb.slots.x_offset + wrt_index;
  if (!fb.slots.input_connected[wrt_port]) return -1;  // reads zeros
  return fb.slots.input_offsets[wrt_port] + wrt_index;
}

// Segments in evaluation order (the outputs the derivatives read, then every block's
// derivatives), each providing block's entries as terms.
void build_segments(const ModelEval& ev, bool all_outputs, JacobianStructure& st) {
  const Model& m = ev.model();
  auto add = [&](int b, int port, int dst, int size, int loop) {
    const FlatBlock& fb = m.blocks()[b];
    const BlockPattern& pat = *fb.pattern;
    JacobianStructure::Segment s{b,   port, st.partial_offset[b] < 0 && !pat.entries.empty(),
                                 dst, size, static_cast<int>(st.terms.size()),
                                 0};
    s.loop = loop;
    if (!s.numeric && !pat.entries.empty())
      for (int i = pat.first(port); i < pat.last(port); ++i) {
        const int e = pat.entry(i);
        const Partial& p = pat.entries[e];
        const int src = source_index(fb, p.wrt_port, p.wrt_index, st.signal_size);
        if (src >= 0) st.terms.push_back({dst + p.of_index, src, st.partial_offset[b] + e});
      }
    s.term_end = static_cast<int>(st.terms.size());
    st.segments.push_back(s);
  };
  for (const OutputEval& e : all_outputs ? m.schedule() : ev.rhs_schedule()) {
    const FlatBlock& fb = m.blocks()[e.block];
    add(e.block, e.port, fb.slots.output_offsets[e.port], fb.block->outputs()[e.port].width,
        e.loop);
  }
  for (int b : m.state_blocks())
    add(b, -1, m.blocks()[b].slots.x_offset, m.blocks()[b].block->num_states(), -1);
}

// Each loop's run of segments (consecutive, as in the schedule) and its torn elements.
void build_loops(const Model& m, JacobianStructure& st) {
  for (std::size_t i = 0; i < st.segments.size(); ++i) {
    const int loop = st.segments[i].loop;
    if (loop < 0 || (i > 0 && st.segments[i - 1].loop == loop)) continue;
    JacobianStructure::Loop g;
    g.begin = static_cast<int>(i);
    g.end = g.begin;
    while (g.end < static_cast<int>(st.segments.size()) && st.segments[g.end].loop == loop) ++g.end;
    for (int t : m.loops()[loop].tears)
      for (int k = 0; k < m.signals()[t].width; ++k) g.tears.push_back(m.signals()[t].offset + k);
    st.segments[i].group = static_cast<int>(st.loops.size());
    st.loops.push_back(std::move(g));
  }
}

// The states each output element depends on, along the evaluation order (a stamp per row
// removes duplicates), then the same for each derivative: the rows of df/dx.
void build_pattern(const Model& m, JacobianStructure& st) {
  std::vector<int> dep_begin(static_cast<std::size_t>(st.signal_size), 0), dep_end(dep_begin);
  std::vector<int> deps;  // the sets of every output element, back to back
  std::vector<int> stamp(static_cast<std::size_t>(st.n), -1);
  std::vector<int> row_begin(static_cast<std::size_t>(st.n), 0), row_end(row_begin);
  int row_id = 0;
  std::vector<int> order;
  // A loop's outputs each depend on everything the loop reads: the union of its rows (whose
  // sources inside the loop were not all known when they were formed) replaces each of them.
  auto merge_loop = [&](const JacobianStructure::Loop& g, int first_dep) {
    const int begin = static_cast<int>(deps.size());
    for (int c = first_dep; c < begin; ++c)
      if (stamp[deps[c]] != row_id) {
        stamp[deps[c]] = row_id;
        deps.push_back(deps[c]);
      }
    ++row_id;
    const int end = static_cast<int>(deps.size());
    for (int k = g.begin; k < g.end; ++k)
      for (int i = 0; i < st.segments[k].size; ++i) {
        dep_begin[st.segments[k].dst + i] = begin;
        dep_end[st.segments[k].dst + i] = end;
      }
  };
  int loop_first_dep = 0, open_loop = -1;  // the loop being walked: its first dependency
  for (std::size_t si = 0; si < st.segments.size(); ++si) {
    const JacobianStructure::Segment& s = st.segments[si];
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
        const int src = source_index(fb, p.wrt_port, p.wrt_index, st.signal_size);
        if (src < 0) continue;
        if (src >= st.signal_size) {
          add(src - st.signal_size);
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
        s.loop >= 0 && (si + 1 == st.segments.size() || st.segments[si + 1].loop != s.loop);
    if (loop_ends) merge_loop(st.loops[open_loop], loop_first_dep);
  }
  std::vector<int> row_start(static_cast<std::size_t>(st.n) + 1, 0), cols;
  for (int i = 0; i < st.n; ++i) {
    cols.insert(cols.end(), deps.begin() + row_begin[i], deps.begin() + row_end[i]);
    row_start[i + 1] = static_cast<int>(cols.size());
  }
  st.pattern = pattern_from_rows(st.n, row_start, cols);
}

}  // namespace

std::shared_ptr<const JacobianStructure> JacobianStructure::of(const ModelEval& ev,
                                                               bool all_outputs) {
  auto built = std::make_shared<JacobianStructure>();
  JacobianStructure& st = *built;
  const Model& m = ev.model();
  st.n = m.num_states();
  st.signal_size = static_cast<int>(ev.signals.size());
  const auto nb = m.blocks().size();

  // The blocks the derivatives read: those with states and those whose outputs they read.
  std::vector<char> relevant(nb, 0);
  for (int b : m.state_blocks()) relevant[b] = 1;
  for (const OutputEval& e : all_outputs ? m.schedule() : ev.rhs_schedule()) relevant[e.block] = 1;
  st.partial_offset.assign(nb, -1);
  st.partial_count.assign(nb, 0);
  st.block_inputs_start.assign(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    const FlatBlock& fb = m.blocks()[b];
    const auto& pattern = fb.pattern->entries;
    if (relevant[b]) {
      if (fb.block->provides_partials() && !pattern.empty()) {
        st.partial_offset[b] = st.values;
        st.partial_count[b] = static_cast<int>(pattern.size());
        st.values += st.partial_count[b];
        st.providers.push_back(static_cast<int>(b));
      } else if (!pattern.empty()) {
        ++st.numeric_blocks;
        for (std::size_t q = 0; q < fb.block->inputs().size(); ++q)
          if (fb.slots.input_connected[q])
            for (int k = 0; k < fb.slots.input_widths[q]; ++k)
              st.block_inputs.push_back(fb.slots.input_offsets[q] + k);
      }
    }
    st.block_inputs_start[b + 1] = static_cast<int>(st.block_inputs.size());
  }
  st.constant =
      st.numeric_blocks == 0 && std::all_of(st.providers.begin(), st.providers.end(),
                                            [&](int b) { return m.blocks()[b].block->linear(); });
  build_segments(ev, all_outputs, st);
  build_loops(m, st);
  build_pattern(m, st);

  std::vector<int> colour = blocksim::sim::colour_columns(st.pattern, st.num_colours);
  st.colour_start.assign(static_cast<std::size_t>(st.num_colours) + 1, 0);
  for (int c : colour) ++st.colour_start[c + 1];
  for (int c = 0; c < st.num_colours; ++c) st.colour_start[c + 1] += st.colour_start[c];
  st.colour_columns.resize(colour.size());
  std::vector<int> next(st.colour_start.begin(), st.colour_start.end() - 1);
  for (int j = 0; j < st.n; ++j) st.colour_columns[next[colour[j]]++] = j;

  for (const auto& seg : st.segments) st.widest = std::max(st.widest, seg.size);
  for (std::size_t b = 0; b < nb; ++b) {
    const int k = st.block_inputs_start[b + 1] - st.block_inputs_start[b];
    st.most_inputs = std::max(st.most_inputs, k + m.blocks()[b].block->num_states());
  }
  return built;
}

JacobianAssembler::JacobianAssembler(ModelEval& ev, double rtol, double atol, bool all_outputs)
    : ev_(ev), rtol_(rtol), atol_(atol), all_outputs_(all_outputs) {
  RunCache& cache = ev.model().run_cache();
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    auto& slot = cache.jacobian[all_outputs ? 1 : 0];
    if (!slot) slot = JacobianStructure::of(ev, all_outputs);
    st_ = slot;
  }
  n_ = st_->n;
  signal_size_ = st_->signal_size;
  for (const JacobianStructure::Loop& l : st_->loops) {
    LoopTangents g;
    g.begin = l.begin;
    g.end = l.end;
    g.tears = l.tears;
    const auto n = static_cast<Eigen::Index>(g.tears.size());
    g.a.resize(n, n);
    g.b.resize(n);
    g.dv.resize(n);
    g.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
    groups_.push_back(std::move(g));
  }
  partials_.assign(static_cast<std::size_t>(std::max(st_->values, 1)), 0.0);
  x_.assign(static_cast<std::size_t>(n_), 0.0);
  fx_.assign(static_cast<std::size_t>(n_), 0.0);
  tangent_.assign(static_cast<std::size_t>(signal_size_ + n_), 0.0);
  dtangent_.assign(static_cast<std::size_t>(n_), 0.0);
  scratch_.assign(static_cast<std::size_t>(st_->widest), 0.0);
  scratch_minus_.assign(static_cast<std::size_t>(st_->widest), 0.0);
  saved_.assign(static_cast<std::size_t>(st_->most_inputs), 0.0);
}

bool JacobianAssembler::prepare_values(double t, const double* fx) {
  if (!fx && st_->numeric_blocks > 0) {
    if (ev_.eval_derivatives(fx_.data()) != 0) return false;
    fx = fx_.data();
  }
  base_f_ = fx;
  const Model& m = ev_.model();
  for (int b : st_->providers) {
    double* v = partials_.data() + st_->partial_offset[b];
    ev_.guarded(b, [&] { m.blocks()[b].block->calc_partials(ev_.context(b), v); });
    if (!all_finite(v, st_->partial_count[b])) {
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
  const bool cache = st_->constant && opened_.empty();
  if (cache && !constant_values_.empty()) {
    std::copy(x, x + n_, x_.begin());
    ev_.set_frame(t, x_.data());
    std::copy(constant_values_.begin(), constant_values_.end(), values);
    return 0;
  }
  const int flag = evaluate_now(t, x, fx, values);
  if (cache && flag == 0) constant_values_.assign(values, values + st_->pattern.nnz());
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
  for (int c = 0; c < st_->num_colours; ++c) {
    const int* first = st_->colour_columns.data() + st_->colour_start[c];
    const int* last = st_->colour_columns.data() + st_->colour_start[c + 1];
    for (const int* j = first; j != last; ++j) {
      const double size = std::max(std::fabs(x_[*j]), typical);
      tangent_[signal_size_ + *j] = srur * (size > 0 ? size : 1.0);
    }
    if (!run_segments()) return 1;
    for (const int* j = first; j != last; ++j) {
      const double inc = tangent_[signal_size_ + *j];
      tangent_[signal_size_ + *j] = 0.0;
      for (int k = st_->pattern.col_start[*j]; k < st_->pattern.col_start[*j + 1]; ++k)
        values[k] = dtangent_[st_->pattern.row[k]] / inc;
    }
  }
  return 0;
}

bool JacobianAssembler::run_segments() {
  for (std::size_t i = 0; i < st_->segments.size(); ++i) {
    const Segment& s = st_->segments[i];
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
      const Term& term = st_->terms[k];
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
    if (!run_segment(st_->segments[k])) return false;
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
  const int* in_first = st_->block_inputs.data() + st_->block_inputs_start[s.block];
  const int n_in = st_->block_inputs_start[s.block + 1] - st_->block_inputs_start[s.block];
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

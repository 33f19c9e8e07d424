// The start of a run and its snapshots (run.hpp, blocksim/snapshot.hpp).
#include <algorithm>
#include <cmath>

#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "run.hpp"
#include "suggest.hpp"

namespace blocksim::sim {

void check_request(const Model& m, const SimOptions& options) {
  if (options.initial_state) check_snapshot_fits(*options.initial_state, m);
  check_sim_options(options);
  // A model compiled to solve algebraic loops is not run with algebraic_loops = "error"
  // (which then behaves as if it had been compiled so).
  m.check_loops_allowed(options.algebraic_loops);
  // Files the blocks write, resolved for this run, before anything runs.
  for (const FlatBlock& fb : m.blocks())
    for (const Block::FileUse& f : fb.block->files()) {
      if (!f.write) continue;
      try {
        resolve_output_name(options.out_dir, f.path, options.run_index, options.overwrite);
      } catch (const Error& e) {
        ParamError named(f.param, e.detail(), e.hint());
        named.add_context(describe_block(fb.path, fb.type));
        throw named;
      }
    }
}

// The states, discrete states and works the run starts from: a snapshot's, then the x0
// overrides. Bad data is a DiagramError or ParamError before anything runs.
void Run::load_initial_state() {
  if (opt_.initial_state) restore(*opt_.initial_state);
  apply_x0();
}

// The instant t0: from a snapshot (no block initialised again and no step hook run: both
// happened at that instant in the run that took it), or with every block initialised.
void Run::begin(double t0) {
  t_ = t0;
  if (opt_.initial_state) {
    instant_.resume(t0, *opt_.initial_state);
    return;
  }
  instant_.start(t0);
  run_step_hooks();
}

void Run::restore(const Snapshot& snap) {
  const Model& m = ev_.model();
  check_snapshot_fits(snap, m);
  if (opt_.t_start != snap.t)
    throw ParamError("t_start",
                     "is " + format_number(opt_.t_start, 17) +
                         " but the initial state was taken at t = " + format_number(snap.t, 17),
                     "a run from a snapshot starts at its time (the CLI and Python set t_start)");
  for (std::size_t b = 0; b < m.blocks().size(); ++b) {
    const FlatBlock& fb = m.blocks()[b];
    const BlockSnapshot& s = snap.blocks[b];
    std::copy(s.x.begin(), s.x.end(), ev_.x.begin() + fb.slots.x_offset);
    std::copy(s.xd.begin(), s.xd.end(), ev_.xd.begin() + fb.slots.xd_offset);
    Work* w = ev_.work_or_null(static_cast<int>(b));
    if (s.has_work != (w != nullptr) || (w && !w->restore(s.work.data(), s.work.size())))
      throw DiagramError(describe_block(fb.path, fb.type) +
                             ": the snapshot's work data is not what this block saves",
                         "the snapshot was written by another version of the block, or edited");
  }
}

void Run::apply_x0() {
  const Model& m = ev_.model();
  for (const auto& [path, values] : opt_.x0) {
    const int b = m.find_block(path);
    if (b < 0) {
      std::vector<std::string> names;
      for (int s : m.state_blocks()) names.push_back(m.blocks()[s].path);
      throw ParamError("x0", "there is no block \"" + path + "\"", suggestion_hint(path, names));
    }
    const FlatBlock& fb = m.blocks()[b];
    const auto nx = static_cast<std::size_t>(fb.block->num_states());
    const std::string who = describe_block(fb.path, fb.type);
    if (nx == 0) throw ParamError("x0", who + " has no continuous states");
    if (values.size() != nx)
      throw ParamError("x0",
                       who + " has " + std::to_string(nx) + " states, got " +
                           std::to_string(values.size()) + " values",
                       "give the block's whole state vector");
    for (double v : values)
      if (!std::isfinite(v)) throw ParamError("x0", who + ": an initial state is not finite");
    std::copy(values.begin(), values.end(), ev_.x.begin() + fb.slots.x_offset);
  }
}

Snapshot Run::capture() const {
  const Model& m = ev_.model();
  Snapshot snap;
  snap.t = t_;
  snap.fingerprint = model_fingerprint(m);
  snap.blocks.resize(m.blocks().size());
  for (std::size_t b = 0; b < m.blocks().size(); ++b) {
    const FlatBlock& fb = m.blocks()[b];
    BlockSnapshot& s = snap.blocks[b];
    s.path = fb.path;
    s.type = fb.type;
    const auto x = ev_.x.begin() + fb.slots.x_offset;
    s.x.assign(x, x + fb.block->num_states());
    const auto xd = ev_.xd.begin() + fb.slots.xd_offset;
    s.xd.assign(xd, xd + fb.block->num_discrete_states());
    s.clocks.assign(fb.block->sample_times().size(), 0);
    const Work* w = ev_.work_or_null(static_cast<int>(b));
    s.has_work = w != nullptr;
    if (w && !w->save(s.work) && snap.unsaveable.empty())
      snap.unsaveable = "the run's state cannot be saved: " + describe_block(fb.path, fb.type) +
                        " keeps a work that has no Work::save";
  }
  instant_.save_clocks(snap.blocks);
  return snap;
}

double Run::driver_output(int offset) {
  const Model& m = ev_.model();
  for (const SignalInfo& s : m.signals()) {
    if (offset < s.offset || offset >= s.offset + s.width) continue;
    std::vector<double> y(static_cast<std::size_t>(s.width));
    ev_.set_frame(t_, ev_.x.data());
    try {
      ev_.block(s.block).block->calc_output(ev_.context(s.block), s.port, y.data());
    } catch (...) {
      ev_.rethrow_naming(s.block);
    }
    return y[static_cast<std::size_t>(offset - s.offset)];
  }
  throw Error("internal: no signal holds element " + std::to_string(offset), "");
}

std::vector<double> Run::derivatives_here() {
  const int n = ev_.model().num_states();
  std::vector<double> dx(static_cast<std::size_t>(std::max(n, 1)), 0.0);
  ev_.set_frame(t_, ev_.x.data());
  ev_.eval_outputs(true);
  if (n > 0 && ev_.eval_derivatives(dx.data()) != 0) ev_.nonfinite.raise();
  dx.resize(static_cast<std::size_t>(n));
  return dx;
}

}  // namespace blocksim::sim

// Model: a diagram compiled to flat form. Subsystems are flattened (paths "sub/block"), every
// continuous state sits in one vector, every output port in one signal buffer, each input is an
// offset into its driver's slot, and outputs are evaluated in a port-level topological order over
// direct-feedthrough edges. Immutable once built; any number of simulations may share one.
// Outputs that feed through to each other in a cycle (an algebraic loop) are refused, or with
// algebraic_loops = "solve" scheduled as a group that the evaluation solves (AlgebraicLoop).
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "blocksim/block.hpp"
#include "blocksim/context.hpp"
#include "blocksim/sim_options.hpp"

namespace blocksim {

class Diagram;
namespace sim {
struct RunCache;  // core/src/run_cache.hpp
}

// A block's Jacobian pattern (Block::jacobian_pattern()) with its entries grouped by the port
// they belong to (derivatives first, then output 0, 1, ...; by row within a port). Built once
// at compile and shared by every run: the evaluation of linear blocks and the Jacobian
// assembly walk it port by port (scanning the whole pattern for each port would cost ports x
// entries: a Demux has up to 1024 ports and 10^6 entries).
struct BlockPattern {
  std::vector<Partial> entries;
  std::vector<int> begin;  // port p's entries: positions begin[p + 1] .. begin[p + 2] - 1
  std::vector<int> order;  // the entry at each position; empty when the entries are in order
  int first(int port) const { return begin[static_cast<std::size_t>(port + 1)]; }
  int last(int port) const { return begin[static_cast<std::size_t>(port + 2)]; }
  int entry(int position) const { return order.empty() ? position : order[position]; }
};

struct FlatBlock {
  std::string path;  // "pid" or "loop/pid" inside subsystems
  std::string type;
  std::shared_ptr<const Block> block;
  BlockSlots slots;
  int zc_offset = 0;  // first zero crossing in the model's zero-crossing vector
  std::shared_ptr<const BlockPattern> pattern;  // of `block`, set at compile
};

struct SignalInfo {
  std::string name;  // "block.port"
  int block = 0;
  int port = 0;
  int offset = 0;
  int width = 1;
};

struct OutputEval {
  int block;
  int port;
  int loop = -1;  // the AlgebraicLoop this step belongs to, -1: none
};

// A strongly connected component of the direct-feedthrough graph, solved at every evaluation:
// its `size` steps are consecutive in the schedule, the torn signals last. Evaluating the steps
// with the torn signals' values assumed recomputes those values; the loop is solved when the
// recomputed values equal the assumed ones.
struct AlgebraicLoop {
  int first = 0, size = 0;  // its steps in the schedule
  std::vector<int> tears;   // indices into signals(), in the order of its last steps
  std::string path;         // a cycle through it, "a.y -> b.u -> b.y -> a.u -> a.y"
};

// What compilation decides that depends on the run's settings.
struct ModelOptions {
  AlgebraicLoops algebraic_loops = AlgebraicLoops::Error;
};
ModelOptions model_options(const SimOptions& options);

class Model {
 public:
  // Throws DiagramError for unconnected inputs, and for algebraic loops unless told to solve
  // them.
  explicit Model(const Diagram& diagram, const ModelOptions& options = {});

  const std::vector<FlatBlock>& blocks() const { return blocks_; }
  const std::vector<OutputEval>& schedule() const { return schedule_; }
  const std::vector<SignalInfo>& signals() const { return signals_; }
  const std::vector<AlgebraicLoop>& loops() const { return loops_; }
  // A hash of the structure (paths, types, states, ports) that a snapshot must fit; computed
  // once here, as every run's final snapshot carries it.
  const std::string& fingerprint() const { return fingerprint_; }
  // A run with algebraic_loops = "error" of a model compiled to solve loops: throws the
  // DiagramError compiling it that way would have thrown.
  void check_loops_allowed(AlgebraicLoops setting) const;
  // A signal by "block.port", including a subsystem's outputs by their own names ("sub.y",
  // an alias of the inner output that drives it); nullptr when unknown.
  const SignalInfo* find_signal(const std::string& name) const;
  int find_block(const std::string& path) const;  // -1 when unknown

  int num_states() const { return num_states_; }
  int num_discrete_states() const { return num_discrete_; }
  int num_zero_crossings() const { return num_zc_; }
  int signal_size() const { return signal_size_; }
  std::vector<double> initial_states() const;
  std::vector<double> initial_discrete_states() const;

  // A copy in which blocks (by index) are replaced by blocks of the same interface (ports and
  // their widths and feedthrough, state counts, zero crossings, sample times, step hook, step
  // limit): a parameter change that keeps the structure, without compiling again. nullptr when
  // a replacement's interface differs (then compile the changed diagram).
  std::shared_ptr<const Model> with_blocks(
      const std::vector<std::pair<int, std::shared_ptr<const Block>>>& replacements) const;

  // True when the events of block b need no solver restart: an observer (Block::observer())
  // whose outputs reach, through direct feedthrough, no input of a block with continuous states
  // or zero crossings. Restarting resets CVODE's order and step size; the simulator skips it at
  // instants where only such blocks handled events.
  bool quiet_events(int b) const { return quiet_[static_cast<std::size_t>(b)] != 0; }

  // Blocks (indices) that have states / zero crossings / a step hook: the loops of the RHS.
  const std::vector<int>& state_blocks() const { return state_blocks_; }
  const std::vector<int>& zc_blocks() const { return zc_blocks_; }
  const std::vector<int>& hook_blocks() const { return hook_blocks_; }
  // What the runs derive from the model alone, built by the first run that needs it (internal
  // to the simulator).
  sim::RunCache& run_cache() const { return *run_cache_; }

 private:
  void build_indices();
  // The schedule and loops_ from the port graph: node -> (successor, via input of its block).
  void schedule_with_loops(const std::vector<std::vector<std::pair<int, int>>>& succ);
  std::vector<FlatBlock> blocks_;
  std::shared_ptr<sim::RunCache> run_cache_;
  std::vector<OutputEval> schedule_;
  std::vector<AlgebraicLoop> loops_;
  std::vector<SignalInfo> signals_;
  std::vector<SignalInfo> aliases_;  // subsystem outputs
  std::unordered_map<std::string, int> block_index_;
  std::unordered_map<std::string, std::size_t> signal_index_;  // signals_, then aliases_
  std::vector<int> state_blocks_, zc_blocks_, hook_blocks_;
  std::vector<char> quiet_;
  int num_states_ = 0, num_discrete_ = 0, num_zc_ = 0, signal_size_ = 0;
  std::string fingerprint_;
};

}  // namespace blocksim

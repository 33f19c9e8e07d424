#include "blocksim/model.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>

#include "blocksim/diagram.hpp"
#include "blocksim/errors.hpp"
#include "blocksim/files.hpp"
#include "blocksim/limits.hpp"
#include "blocksim/subsystem.hpp"
#include "run_cache.hpp"

namespace blocksim {
namespace {

using Graph = std::vector<std::vector<std::pair<int, int>>>;  // node -> (successor, via input)

struct FlatPort {
  int block;
  int port;
};

// Flattening: one instance per subsystem occurrence (the tree walk recurses at most
// kMaxSubsystemDepth deep), then every input resolved to the flat output that drives it by
// following wires through Inport/Outport/Subsystem ports iteratively, each wire once (memoised),
// so feedback between subsystems and long pass-through chains cost linear time.
class Flattener {
 public:
  std::vector<FlatBlock> blocks;
  // For each flat block and input port: its driver (if any).
  std::vector<std::vector<std::optional<FlatPort>>> drivers;
  // Inputs fed (through any nesting) by an Inport that nothing drives: the Inport's path.
  std::map<std::pair<int, int>, std::string> undriven;
  // "sub.out" and "a/sub.out" names of subsystem outputs -> the flat output behind them.
  std::vector<std::pair<std::string, FlatPort>> aliases;

  explicit Flattener(const Diagram& top) {
    add_instance(top, "", -1, -1);
    for (std::size_t i = 0; i < instances_.size(); ++i) connect_instance(static_cast<int>(i));
  }

 private:
  struct Instance {
    const Diagram* diagram;
    std::string prefix;         // "" or "a/b/"
    int parent, entry;          // the Subsystem entry in the parent that this instance is
    std::vector<int> flat;      // entry -> flat block, or -1
    std::vector<int> child;     // entry -> instance of a subsystem, or -1
    std::vector<int> out_base;  // entry -> first id of its outputs in resolved_
  };
  static constexpr int kUnknown = -3, kVisiting = -2, kUndriven = -1;

  void add_instance(const Diagram& d, const std::string& prefix, int parent, int entry) {
    const int id = static_cast<int>(instances_.size());
    instances_.push_back({&d, prefix, parent, entry, {}, {}, {}});
    const auto& entries = d.entries();
    std::vector<int> flat(entries.size(), -1), child(entries.size(), -1), base(entries.size());
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const BlockEntry& e = entries[k];
      base[k] = static_cast<int>(resolved_.size());
      resolved_.resize(resolved_.size() + e.block->outputs().size(), kUnknown);
      if (dynamic_cast<const FlattenedBlock*>(e.block.get())) continue;  // structure only
      flat[k] = static_cast<int>(blocks.size());
      FlatBlock fb;
      fb.path = prefix + e.name;
      fb.type = e.type;
      fb.block = e.block;
      blocks.push_back(std::move(fb));
      drivers.emplace_back(e.block->inputs().size());
    }
    instances_[id].flat = std::move(flat);
    instances_[id].out_base = std::move(base);
    for (std::size_t k = 0; k < entries.size(); ++k) {
      if (!entries[k].subsystem) continue;
      child[k] = static_cast<int>(instances_.size());
      add_instance(*entries[k].subsystem, prefix + entries[k].name + "/", id, static_cast<int>(k));
    }
    instances_[id].child = std::move(child);
  }

  void connect_instance(int id) {
    const Instance& in = instances_[id];
    const Diagram& d = *in.diagram;
    for (const auto& name : d.outports())
      if (!d.driver_of({name, 0}))
        throw DiagramError("Outport \"" + in.prefix + name + "\" is not driven",
                           "connect a signal to it, or remove it");
    for (const auto& c : d.connections()) {
      const int k = d.entry_index(c.to.block);
      const int b = in.flat[k];
      if (b < 0) continue;  // a Subsystem or Outport: resolved from the other side
      const int src = resolve(id, c.from);
      if (src >= 0) drivers[b][c.to.port] = flat_port(src);
      if (src == kUndriven && !undriven_via_.empty()) undriven[{b, c.to.port}] = undriven_via_;
    }
    for (std::size_t k = 0; k < d.entries().size(); ++k) {  // subsystem outputs by name
      const BlockEntry& e = d.entries()[k];
      if (!e.subsystem) continue;
      const auto& outs = e.subsystem->outports();
      for (std::size_t i = 0; i < outs.size(); ++i) {
        const int src = resolve(id, {e.name, static_cast<int>(i)});
        if (src >= 0) aliases.push_back({in.prefix + e.name + "." + outs[i], flat_port(src)});
      }
    }
  }

  FlatPort flat_port(int id) const { return flat_ports_[id]; }

  // The flat output (an index into flat_ports_) behind output `from` of instance `inst`, or
  // kUndriven. Follows the wire step by step; every output visited gets the answer.
  int resolve(int inst, PortRef from) {
    std::vector<int>& path = path_;
    path.clear();
    undriven_via_.clear();
    int answer = kUndriven;
    for (;;) {
      const Instance& in = instances_[inst];
      const Diagram& d = *in.diagram;
      const int k = d.entry_index(from.block);
      const int id = in.out_base[k] + from.port;
      if (resolved_[id] == kVisiting) throw wire_loop(inst, from);
      if (resolved_[id] != kUnknown) {
        answer = resolved_[id];
        if (answer == kUndriven) undriven_via_ = undriven_name_[id];
        break;
      }
      resolved_[id] = kVisiting;
      path.push_back(id);
      const BlockEntry& e = d.entries()[k];
      const Connection* c = nullptr;
      if (in.flat[k] >= 0) {  // a block: the answer
        answer = static_cast<int>(flat_ports_.size());
        flat_ports_.push_back({in.flat[k], from.port});
        break;
      }
      if (e.subsystem) {  // into the subsystem, to what drives its Outport
        const int child = in.child[k];
        const Diagram& inner = *instances_[child].diagram;
        c = inner.driver_of({inner.outports()[from.port], 0});
        inst = child;
      } else {  // an Inport: out to what drives the subsystem's input in the parent
        if (in.parent >= 0) {
          const Instance& parent = instances_[in.parent];
          const std::string& sub = parent.diagram->entries()[in.entry].name;
          c = parent.diagram->driver_of({sub, d.port_position(e.name)});
        }
        if (!c) undriven_via_ = in.prefix + e.name;
        inst = in.parent;
      }
      if (!c) break;
      from = c->from;
    }
    for (int id : path) {
      resolved_[id] = answer;
      if (answer == kUndriven && !undriven_via_.empty()) undriven_name_[id] = undriven_via_;
    }
    return answer;
  }

  DiagramError wire_loop(int inst, const PortRef& from) const {
    const Instance& in = instances_[inst];
    return DiagramError("subsystem ports wired in a loop with no block inside it, through " +
                            in.prefix + from.block,
                        "a signal must start at a block's output; remove the loop of wires");
  }

  std::vector<Instance> instances_;
  std::vector<int> resolved_;         // every output of every entry: answer, or kUnknown...
  std::vector<FlatPort> flat_ports_;  // answers
  std::map<int, std::string> undriven_name_;
  std::vector<int> path_;
  std::string undriven_via_;
};

std::string out_name(const std::vector<FlatBlock>& blocks, int b, int p) {
  return blocks[b].path + "." + blocks[b].block->outputs()[p].name;
}
std::string in_name(const std::vector<FlatBlock>& blocks, int b, int p) {
  return blocks[b].path + "." + blocks[b].block->inputs()[p].name;
}

// Strongly connected components of the port graph by Tarjan's algorithm with an explicit stack
// (models may have more blocks than the call stack has frames). comp[n] is n's component; a
// component's number is below those of every component it is reached from.
std::vector<int> strong_components(const Graph& succ, int& count) {
  const int nn = static_cast<int>(succ.size());
  std::vector<int> index(nn, -1), low(nn, 0), comp(nn, -1), stack;
  std::vector<std::pair<int, std::size_t>> calls;  // (node, next successor to visit)
  int next_index = 0;
  count = 0;
  auto visit = [&](int n) {
    index[n] = low[n] = next_index++;
    stack.push_back(n);
    calls.push_back({n, 0});
  };
  for (int s = 0; s < nn; ++s) {
    if (index[s] >= 0) continue;
    visit(s);
    while (!calls.empty()) {
      const int v = calls.back().first;
      const std::size_t i = calls.back().second++;
      if (i < succ[v].size()) {
        const int w = succ[v][i].first;
        if (index[w] < 0)
          visit(w);
        else if (comp[w] < 0)  // on the stack
          low[v] = std::min(low[v], index[w]);
        continue;
      }
      calls.pop_back();
      if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[v]);
      if (low[v] != index[v]) continue;
      int w;
      do {
        w = stack.back();
        stack.pop_back();
        comp[w] = count;
      } while (w != v);
      ++count;
    }
  }
  return comp;
}

// For each node, one predecessor (from node, via input) that `keep(from, to)` accepts, or -1.
template <class Keep>
std::vector<std::pair<int, int>> predecessors(const Graph& succ, Keep keep) {
  std::vector<std::pair<int, int>> pred(succ.size(), {-1, -1});
  for (std::size_t n = 0; n < succ.size(); ++n)
    for (auto [m, via] : succ[n])
      if (keep(static_cast<int>(n), m)) pred[m] = {static_cast<int>(n), via};
  return pred;
}

// A cycle found by walking predecessors from `start` until a node repeats (every node on the
// way must have one), in signal-flow order: "a.y -> b.u -> b.y -> a.u -> a.y". `seen`: one
// entry per node, all -1, left so.
std::string describe_cycle(int start, const std::vector<std::pair<int, int>>& pred,
                           const std::vector<SignalInfo>& signals,
                           const std::vector<FlatBlock>& blocks, std::vector<int>& seen) {
  std::vector<int> path;
  int n = start;
  while (seen[n] < 0) {
    seen[n] = static_cast<int>(path.size());
    path.push_back(n);
    n = pred[n].first;
  }
  std::vector<int> cycle(path.begin() + seen[n], path.end());
  for (int p : path) seen[p] = -1;
  std::reverse(cycle.begin(), cycle.end());  // now in signal-flow order
  std::string text;
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    const int from = cycle[i], to = cycle[(i + 1) % cycle.size()];
    const int via = pred[to].second;
    text += signals[from].name + " -> " + in_name(blocks, signals[to].block, via) + " -> ";
  }
  return text + signals[cycle[0]].name;
}

DiagramError loop_error(const std::string& cycle) {
  return DiagramError(
      "algebraic loop: " + cycle,
      "break the loop with a block whose output does not feed through "
      "(Integrator, TransferFunction with more poles than zeros, UnitDelay, Memory, "
      "TransportDelay)");
}

// The evaluation order of one loop's nodes (a strongly connected component), choosing its tears
// greedily: nodes go in Kahn's manner as their predecessors in the loop allow; when none can,
// the remaining node with the most remaining successors is torn (its value assumed, so that
// they may go on). Torn nodes go last, so that evaluating them recomputes what was assumed.
// `indeg`: one entry per node, scratch.
std::vector<int> order_loop(const std::vector<int>& nodes, const Graph& succ,
                            const std::vector<int>& comp, std::vector<int>& indeg,
                            std::vector<int>& tears) {
  const int c = comp[nodes[0]];
  for (int n : nodes) indeg[n] = 0;
  for (int n : nodes)
    for (auto [m, via] : succ[n])
      if (comp[m] == c) ++indeg[m];
  std::vector<int> order, ready;
  auto release = [&](int n) {  // n's value is known from now on
    indeg[n] = -1;
    for (auto [m, via] : succ[n])
      if (comp[m] == c && indeg[m] > 0 && --indeg[m] == 0) ready.push_back(m);
  };
  std::size_t placed = 0;
  while (placed < nodes.size()) {
    while (!ready.empty()) {
      const int n = ready.back();
      ready.pop_back();
      order.push_back(n);
      release(n);
      ++placed;
    }
    if (placed == nodes.size()) break;
    int best = -1, most = -1;
    for (int n : nodes) {
      if (indeg[n] <= 0) continue;
      int out = 0;
      for (auto [m, via] : succ[n]) out += comp[m] == c && indeg[m] > 0 ? 1 : 0;
      if (out > most) best = n, most = out;
    }
    tears.push_back(best);
    release(best);
    ++placed;
  }
  for (int n : nodes) indeg[n] = -1;
  order.insert(order.end(), tears.begin(), tears.end());
  return order;
}

// Model::quiet_events for every block.
std::vector<char> quiet_blocks(const std::vector<FlatBlock>& blocks,
                               const std::vector<OutputEval>& schedule, std::size_t num_signals,
                               const std::vector<std::vector<std::optional<FlatPort>>>& drivers,
                               const std::vector<std::vector<int>>& node_of, bool loops) {
  const int nb = static_cast<int>(blocks.size());
  // Whether a signal reaches a block with continuous states or zero crossings: its readers'
  // dynamics, or through their feedthrough their outputs' reach (later in the schedule, so
  // known when the schedule is walked backwards; inside an algebraic loop not always, so with
  // loops the walk is repeated until nothing changes).
  std::vector<std::vector<std::pair<int, int>>> readers(num_signals);  // (block, input)
  for (int b = 0; b < nb; ++b)
    for (std::size_t q = 0; q < drivers[b].size(); ++q)
      if (const auto& d = drivers[b][q]) readers[node_of[d->block][d->port]].push_back({b, int(q)});
  std::vector<char> reaches(num_signals, 0);
  for (bool changed = true; changed; changed = changed && loops) {
    changed = false;
    for (auto it = schedule.rbegin(); it != schedule.rend(); ++it) {
      const int node = node_of[it->block][it->port];
      for (auto [c, q] : readers[node]) {
        const Block& blk = *blocks[c].block;
        bool r = blk.num_states() > 0 || !blk.zero_crossings().empty();
        for (std::size_t p = 0; !r && p < blk.outputs().size(); ++p) {
          const auto& ft = blk.outputs()[p].feedthrough;
          r = reaches[node_of[c][p]] && std::find(ft.begin(), ft.end(), q) != ft.end();
        }
        if (r && !reaches[node]) {
          reaches[node] = 1;
          changed = true;
        }
      }
    }
  }
  std::vector<char> out(blocks.size(), 0);
  for (int b = 0; b < nb; ++b) {
    const Block& blk = *blocks[b].block;
    bool quiet = blk.observer() && blk.num_states() == 0;
    for (int node : node_of[b]) quiet = quiet && !reaches[node];
    out[b] = quiet ? 1 : 0;
  }
  return out;
}

// Refuses a model beyond kMaxModelElements before any buffer is sized (the sizes below are
// ints). Diagrams built in code reach here without the loader's running count.
void check_model_size(const std::vector<FlatBlock>& blocks) {
  long long total = 0, largest = -1;
  std::size_t which = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const Block& blk = *blocks[b].block;
    long long n = blk.num_states() + blk.num_discrete_states() +
                  static_cast<long long>(blk.zero_crossings().size());
    for (const auto& o : blk.outputs()) n += o.width;
    total += n;
    if (n > largest) {
      largest = n;
      which = b;
    }
  }
  if (total > kMaxModelElements)
    throw DiagramError("the model has " + std::to_string(total) +
                           " signal, state and zero-crossing elements, more than " +
                           std::to_string(kMaxModelElements) + " (the largest block, \"" +
                           blocks[which].path + "\", has " + std::to_string(largest) + ")",
                       "reduce the widths or the number of blocks");
}

// Two blocks writing one file would interleave or replace each other's rows: refused here, where
// a subsystem used twice shows as its two instances. Names are compared as written, with "./"
// and doubled slashes dropped ("{run}" makes the runs' files differ, not the blocks').
void check_written_files(const std::vector<FlatBlock>& blocks) {
  std::map<std::string, std::size_t> writer;
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (const Block::FileUse& f : blocks[b].block->files()) {
      if (!f.write) continue;
      std::string key;
      for (const std::string& part : name_parts(f.path)) key += (key.empty() ? "" : "/") + part;
      const auto [it, first] = writer.emplace(key, b);
      if (!first)
        throw DiagramError(describe_block(blocks[b].path, blocks[b].type) + " and " +
                               describe_block(blocks[it->second].path, blocks[it->second].type) +
                               " both write \"" + excerpt(f.path, 200) + "\"",
                           "give each its own file name");
    }
}

// The Jacobian patterns of all blocks together at most kMaxModelElements entries, counted
// before any is built (each block's own limit is pattern_of's).
void check_pattern_sizes(const std::vector<FlatBlock>& blocks) {
  long long total = 0, largest = -1;
  std::size_t which = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const long long n = blocks[b].block->jacobian_pattern_size();
    total += n;
    if (n > largest) {
      largest = n;
      which = b;
    }
  }
  if (total > kMaxModelElements && largest <= kMaxBlockElements)
    throw DiagramError("the blocks' Jacobian patterns would have " + std::to_string(total) +
                           " entries together, more than " + std::to_string(kMaxModelElements) +
                           " (the largest, " +
                           describe_block(blocks[which].path, blocks[which].type) + ", has " +
                           std::to_string(largest) + ")",
                       "declare the partials of blocks that declare none (declare_partial, "
                       "docs/custom-blocks.md), or reduce the widths");
}

// The block's pattern, grouped by port; refused beyond kMaxBlockElements before it is built
// (a block that declares no pattern is taken to be dense: a wide one would exhaust memory).
std::shared_ptr<const BlockPattern> pattern_of(const FlatBlock& fb) {
  const Block& blk = *fb.block;
  const long long size = blk.jacobian_pattern_size();
  if (size > kMaxBlockElements)
    throw DiagramError(
        describe_block(fb.path, fb.type) + ": its Jacobian pattern would have " +
            std::to_string(size) + " entries, more than " + std::to_string(kMaxBlockElements) +
            (blk.declares_pattern() ? ""
                                    : " (it declares no partial derivatives, so every output and "
                                      "derivative is taken to depend on every input and state)"),
        "declare the block's partials (declare_partial, docs/custom-blocks.md), "
        "or split it into narrower blocks");
  auto g = std::make_shared<BlockPattern>();
  g->entries = blk.jacobian_pattern();
  const std::vector<Partial>& entries = g->entries;
  const int outputs = static_cast<int>(blk.outputs().size());
  g->begin.assign(static_cast<std::size_t>(outputs) + 2, 0);
  for (const Partial& p : entries) ++g->begin[p.of_port + 2];  // counts, shifted by one
  for (int k = 1; k < outputs + 2; ++k) g->begin[k] += g->begin[k - 1];
  const auto before = [](const Partial& a, const Partial& b) {
    return a.of_port != b.of_port ? a.of_port < b.of_port : a.of_index < b.of_index;
  };
  if (std::is_sorted(entries.begin(), entries.end(), before)) return g;  // the usual case
  g->order.resize(entries.size());
  std::vector<int> next(g->begin.begin(), g->begin.end() - 1);
  for (std::size_t e = 0; e < entries.size(); ++e)
    g->order[next[entries[e].of_port + 1]++] = static_cast<int>(e);
  const auto by_row = [&](int a, int b) { return entries[a].of_index < entries[b].of_index; };
  for (int k = 0; k <= outputs; ++k)  // by row, entries of one row in declaration order
    std::stable_sort(g->order.begin() + g->begin[k], g->order.begin() + g->begin[k + 1], by_row);
  return g;
}

// FNV-1a over the structure a snapshot must fit (blocksim/snapshot.hpp).
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void text(const std::string& s) {
    bytes(s.data(), s.size());
    number(static_cast<long>(s.size()));
  }
  void number(long v) { bytes(&v, sizeof v); }
};

std::string fingerprint_of(const std::vector<FlatBlock>& blocks) {
  Fnv f;
  f.number(static_cast<long>(blocks.size()));
  for (const FlatBlock& fb : blocks) {
    const Block& b = *fb.block;
    f.text(fb.path);
    f.text(fb.type);
    f.number(b.num_states());
    f.number(b.num_discrete_states());
    f.number(static_cast<long>(b.zero_crossings().size()));
    f.number(static_cast<long>(b.sample_times().size()));
    for (const auto& in : b.inputs()) f.number(in.width);
    f.number(-1);
    for (const auto& out : b.outputs()) f.number(out.width);
  }
  static const char* hex = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 0; i < 16; ++i) s[15 - i] = hex[(f.h >> (4 * i)) & 15];
  return s;
}

}  // namespace

Model::Model(const Diagram& diagram, const ModelOptions& options)
    : run_cache_(std::make_shared<sim::RunCache>()) {
  Flattener f(diagram);
  blocks_ = std::move(f.blocks);
  check_model_size(blocks_);
  check_pattern_sizes(blocks_);
  check_written_files(blocks_);
  for (FlatBlock& fb : blocks_) fb.pattern = pattern_of(fb);
  fingerprint_ = fingerprint_of(blocks_);
  const int nb = static_cast<int>(blocks_.size());

  // Signal buffer: every output port, then one zero slot for unconnected optional inputs.
  std::vector<std::vector<int>> node_of(nb);  // (block, port) -> node id
  for (int b = 0; b < nb; ++b) {
    const Block& blk = *blocks_[b].block;
    for (std::size_t p = 0; p < blk.outputs().size(); ++p) {
      SignalInfo s;
      s.name = out_name(blocks_, b, static_cast<int>(p));
      s.block = b;
      s.port = static_cast<int>(p);
      s.offset = signal_size_;
      s.width = blk.outputs()[p].width;
      signal_size_ += s.width;
      node_of[b].push_back(static_cast<int>(signals_.size()));
      blocks_[b].slots.output_offsets.push_back(s.offset);
      signals_.push_back(std::move(s));
    }
  }
  int zero_width = 0;
  for (const auto& fb : blocks_)
    for (const auto& in : fb.block->inputs()) zero_width = std::max(zero_width, in.width);
  const int zero_slot = signal_size_;
  signal_size_ += zero_width;

  // Slots and input resolution.
  for (int b = 0; b < nb; ++b) {
    FlatBlock& fb = blocks_[b];
    const Block& blk = *fb.block;
    fb.slots.index = b;
    fb.slots.x_offset = num_states_;
    fb.slots.xd_offset = num_discrete_;
    fb.zc_offset = num_zc_;
    num_states_ += blk.num_states();
    num_discrete_ += blk.num_discrete_states();
    num_zc_ += static_cast<int>(blk.zero_crossings().size());
    for (std::size_t i = 0; i < blk.inputs().size(); ++i) {
      const auto& drv = f.drivers[b][i];
      if (!drv && !blk.inputs()[i].optional) {
        const auto via = f.undriven.find({b, static_cast<int>(i)});
        if (via != f.undriven.end())
          throw DiagramError("input " + in_name(blocks_, b, static_cast<int>(i)) +
                                 " is fed by Inport \"" + via->second + "\", which nothing drives",
                             "this diagram is a subsystem: use it as a block in a diagram that "
                             "connects its inputs");
        throw DiagramError(
            "input " + in_name(blocks_, b, static_cast<int>(i)) + " is not connected",
            "connect it, or feed it from a Constant block");
      }
      fb.slots.input_offsets.push_back(drv ? blocks_[drv->block].slots.output_offsets[drv->port]
                                           : zero_slot);
      fb.slots.input_widths.push_back(blk.inputs()[i].width);
      fb.slots.input_connected.push_back(drv ? 1 : 0);
    }
    if (blk.num_states() > 0) state_blocks_.push_back(b);
    if (!blk.zero_crossings().empty()) zc_blocks_.push_back(b);
    if (blk.wants_step_hook()) hook_blocks_.push_back(b);
  }
  // The slots copied together: their offset arrays then sit side by side in memory, which a
  // large model's evaluation walks in block order (built above, they are spread among the
  // names and signals allocated in between). Runs read them in place.
  {
    std::vector<BlockSlots> compact(blocks_.size());
    for (std::size_t b = 0; b < blocks_.size(); ++b) compact[b] = blocks_[b].slots;
    for (std::size_t b = 0; b < blocks_.size(); ++b) blocks_[b].slots = std::move(compact[b]);
  }

  // Port-level dependency graph: node (A, r) -> (B, p) when B's output p feeds through from an
  // input driven by A.r. Kahn's algorithm gives the evaluation order.
  const int nn = static_cast<int>(signals_.size());
  Graph succ(nn);
  std::vector<int> indegree(nn, 0);
  for (int b = 0; b < nb; ++b) {
    const Block& blk = *blocks_[b].block;
    for (std::size_t p = 0; p < blk.outputs().size(); ++p) {
      for (int q : blk.outputs()[p].feedthrough) {
        const auto& drv = f.drivers[b][q];
        if (!drv) continue;
        succ[node_of[drv->block][drv->port]].push_back({node_of[b][p], q});
        ++indegree[node_of[b][p]];
      }
    }
  }
  std::vector<int> ready;
  for (int n = nn - 1; n >= 0; --n)
    if (indegree[n] == 0) ready.push_back(n);
  while (!ready.empty()) {
    const int n = ready.back();
    ready.pop_back();
    schedule_.push_back({signals_[n].block, signals_[n].port});
    for (auto [m, via] : succ[n])
      if (--indegree[m] == 0) ready.push_back(m);
  }
  for (const auto& [name, port] : f.aliases) {
    SignalInfo s = signals_[node_of[port.block][port.port]];
    s.name = name;
    aliases_.push_back(std::move(s));
  }
  build_indices();
  if (static_cast<int>(schedule_.size()) == nn) {
    quiet_ = quiet_blocks(blocks_, schedule_, signals_.size(), f.drivers, node_of, false);
    return;
  }

  if (options.algebraic_loops == AlgebraicLoops::Solve) {
    schedule_.clear();
    schedule_with_loops(succ);
    quiet_ = quiet_blocks(blocks_, schedule_, signals_.size(), f.drivers, node_of, true);
    return;
  }
  // An algebraic loop: a cycle among the unscheduled nodes (each has an unscheduled predecessor).
  int start = 0;
  while (indegree[start] == 0) ++start;
  std::vector<int> seen(nn, -1);
  const auto pred =
      predecessors(succ, [&](int n, int m) { return indegree[n] > 0 && indegree[m] > 0; });
  throw loop_error(describe_cycle(start, pred, signals_, blocks_, seen));
}

// The strongly connected components in topological order (Tarjan numbers every component
// below those it is reached from: decreasing numbers), each loop's steps together in the order
// order_loop() chooses.
void Model::schedule_with_loops(const Graph& succ) {
  const int nn = static_cast<int>(succ.size());
  int count = 0;
  const std::vector<int> comp = strong_components(succ, count);
  std::vector<int> comp_start(static_cast<std::size_t>(count) + 1, 0), members(nn);
  for (int n = 0; n < nn; ++n) ++comp_start[comp[n] + 1];
  for (int c = 0; c < count; ++c) comp_start[c + 1] += comp_start[c];
  std::vector<int> next(comp_start.begin(), comp_start.end() - 1);
  for (int n = 0; n < nn; ++n) members[next[comp[n]]++] = n;
  const auto pred = predecessors(succ, [&](int n, int m) { return comp[n] == comp[m]; });
  std::vector<int> scratch(nn, -1);
  for (int c = count - 1; c >= 0; --c) {
    const int n0 = members[comp_start[c]];
    if (comp_start[c + 1] - comp_start[c] == 1 && pred[n0].first < 0) {  // not even a self-loop
      schedule_.push_back({signals_[n0].block, signals_[n0].port});
      continue;
    }
    const std::vector<int> nodes(members.begin() + comp_start[c],
                                 members.begin() + comp_start[c + 1]);
    AlgebraicLoop loop;
    loop.first = static_cast<int>(schedule_.size());
    loop.size = static_cast<int>(nodes.size());
    const std::vector<int> steps = order_loop(nodes, succ, comp, scratch, loop.tears);
    loop.path = describe_cycle(n0, pred, signals_, blocks_, scratch);
    const int id = static_cast<int>(loops_.size());
    for (int n : steps) schedule_.push_back({signals_[n].block, signals_[n].port, id});
    loops_.push_back(std::move(loop));
  }
}

void Model::check_loops_allowed(AlgebraicLoops setting) const {
  if (setting == AlgebraicLoops::Error && !loops_.empty()) throw loop_error(loops_[0].path);
}

ModelOptions model_options(const SimOptions& options) {
  ModelOptions m;
  m.algebraic_loops = options.algebraic_loops;
  return m;
}

const SignalInfo* Model::find_signal(const std::string& name) const {
  const auto it = signal_index_.find(name);
  if (it == signal_index_.end()) return nullptr;
  return it->second < signals_.size() ? &signals_[it->second]
                                      : &aliases_[it->second - signals_.size()];
}

int Model::find_block(const std::string& path) const {
  const auto it = block_index_.find(path);
  return it == block_index_.end() ? -1 : it->second;
}

void Model::build_indices() {
  for (std::size_t b = 0; b < blocks_.size(); ++b)
    block_index_.emplace(blocks_[b].path, static_cast<int>(b));
  for (std::size_t i = 0; i < signals_.size(); ++i) signal_index_.emplace(signals_[i].name, i);
  for (std::size_t i = 0; i < aliases_.size(); ++i)
    signal_index_.emplace(aliases_[i].name, signals_.size() + i);
}

namespace {

bool same_interface(const Block& a, const Block& b) {
  const auto& ai = a.inputs();
  const auto& bi = b.inputs();
  const auto& ao = a.outputs();
  const auto& bo = b.outputs();
  if (ai.size() != bi.size() || ao.size() != bo.size()) return false;
  for (std::size_t i = 0; i < ai.size(); ++i)
    if (ai[i].name != bi[i].name || ai[i].width != bi[i].width || ai[i].optional != bi[i].optional)
      return false;
  for (std::size_t i = 0; i < ao.size(); ++i)
    if (ao[i].name != bo[i].name || ao[i].width != bo[i].width ||
        ao[i].feedthrough != bo[i].feedthrough || ao[i].reads_all_inputs != bo[i].reads_all_inputs)
      return false;
  const auto& az = a.zero_crossings();
  const auto& bz = b.zero_crossings();
  if (az.size() != bz.size()) return false;
  for (std::size_t i = 0; i < az.size(); ++i)
    if (az[i].name != bz[i].name || az[i].direction != bz[i].direction) return false;
  const auto& as = a.sample_times();
  const auto& bs = b.sample_times();
  if (as.size() != bs.size()) return false;
  for (std::size_t i = 0; i < as.size(); ++i)
    if (as[i].period != bs[i].period || as[i].offset != bs[i].offset) return false;
  return a.num_states() == b.num_states() && a.num_discrete_states() == b.num_discrete_states() &&
         a.wants_step_hook() == b.wants_step_hook() && a.max_step() == b.max_step() &&
         a.observer() == b.observer();
}

}  // namespace

std::shared_ptr<const Model> Model::with_blocks(
    const std::vector<std::pair<int, std::shared_ptr<const Block>>>& replacements) const {
  for (const auto& [index, block] : replacements)
    if (index < 0 || index >= static_cast<int>(blocks_.size()) || !block ||
        !same_interface(*blocks_[static_cast<std::size_t>(index)].block, *block))
      return nullptr;
  auto copy = std::make_shared<Model>(*this);
  copy->run_cache_ = std::make_shared<sim::RunCache>();  // other blocks, other structure
  for (const auto& [index, block] : replacements) {
    FlatBlock& fb = copy->blocks_[static_cast<std::size_t>(index)];
    fb.block = block;
    fb.pattern = pattern_of(fb);
  }
  return copy;
}

std::vector<double> Model::initial_states() const {
  std::vector<double> x;
  for (const auto& fb : blocks_)
    x.insert(x.end(), fb.block->initial_states().begin(), fb.block->initial_states().end());
  return x;
}

std::vector<double> Model::initial_discrete_states() const {
  std::vector<double> xd;
  for (const auto& fb : blocks_)
    xd.insert(xd.end(), fb.block->initial_discrete_states().begin(),
              fb.block->initial_discrete_states().end());
  return xd;
}

}  // namespace blocksim
